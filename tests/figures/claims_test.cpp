// Claims judged on ensembles (SPEC §6), on studies made up here: a verdict
// needs enough realisations, waiting times go by Kaplan-Meier with the runs
// that did not rise censored, and claim 8 by Fisher's exact test.
#include <gtest/gtest.h>

#include "figures/claims.h"

namespace shakebox::figures {
namespace {

// A rise run: the intruder rose after `waiting_s`, or (waiting_s < 0) not
// within `run_s`.
RunResult riseRun(const std::string& recipe, std::uint64_t seed, double waiting_s,
                  double run_s = 90.0) {
  RunResult r;
  r.recipe = recipe;
  r.seed = seed;
  r.ok = true;
  r.results.has_intruder = true;
  auto& in = r.results.intruder;
  in.time_s = {0.0, run_s};
  in.height_cm = {6.0, 6.0};
  in.rose = waiting_s >= 0;
  in.waiting_time_s = in.rose ? waiting_s : 0.0;
  return r;
}

Claim claim(const Study& s, int number) {
  for (const Claim& c : evaluateClaims(s))
    if (c.number == number) return c;
  return {};
}

TEST(ClaimsOnEnsembles, LoweredStartsThatRiseLessAreJudgedByFisher) {
  Study s;
  // Usual start: 6 of 8 rose; one row lower: 0 of 8. One-sided Fisher: 8
  // lowered runs drawn from 16 with 6 risen, none of them risen:
  // p = C(6,0) C(10,8) / C(16,8) = 45 / 12870 = 0.0035.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    s.runs.push_back(riseRun("onset_r4.0", seed, seed <= 6 ? 20.0 + double(seed) : -1.0));
    s.runs.push_back(riseRun("onset_r4.0_low", seed, -1.0));
  }
  Claim c = claim(s, 8);
  EXPECT_EQ(c.verdict, Verdict::Reproduced) << c.why;
  EXPECT_NE(c.why.find("6/8 usual starts rose, 0/8 lowered ones"), std::string::npos) << c.why;
  EXPECT_NE(c.why.find("p = 0.0035"), std::string::npos) << c.why;
  // One run each that points the same way decides nothing.
  Study one;
  one.runs.push_back(riseRun("onset_r4.0", 1, 14.8));
  one.runs.push_back(riseRun("onset_r4.0_low", 1, -1.0));
  c = claim(one, 8);
  EXPECT_EQ(c.verdict, Verdict::Inconclusive);
  EXPECT_NE(c.why.find("one run per case, too few realisations"), std::string::npos) << c.why;
}

TEST(ClaimsOnEnsembles, WaitingTimesGoByKaplanMeier) {
  Study s;
  // R1 = 4 rises at once in every packing; the smaller ones wait 25-40 s,
  // R1 = 3.5 in 5 of 8 packings within 90 s (3 censored): its median is
  // still reached.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    s.runs.push_back(riseRun("rise_r4.0", seed, 1.0 + 0.2 * double(seed)));
    for (const char* R : {"2.0", "2.5", "3.0"})
      s.runs.push_back(riseRun(std::string("rise_r") + R, seed, 25.0 + double(seed)));
    s.runs.push_back(riseRun("rise_r3.5", seed, seed <= 5 ? 30.0 + double(seed) : -1.0));
  }
  Claim c = claim(s, 5);
  EXPECT_EQ(c.verdict, Verdict::Reproduced) << c.why;
  EXPECT_NE(c.ours.find("R1 = 3.5: 5/8 rose, Kaplan–Meier median 34 s"), std::string::npos)
      << c.ours;
  // Most of R1 = 4's packings do not rise: not at once, whatever the rest.
  Study late;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    late.runs.push_back(riseRun("rise_r4.0", seed, seed <= 2 ? 3.0 : -1.0));
    for (const char* R : {"2.0", "2.5", "3.0", "3.5"})
      late.runs.push_back(riseRun(std::string("rise_r") + R, seed, 30.0));
  }
  c = claim(late, 5);
  EXPECT_EQ(c.verdict, Verdict::NotReproduced) << c.why;
  EXPECT_NE(c.why.find("R1 = 4 does not rise at once"), std::string::npos) << c.why;
}

}  // namespace
}  // namespace shakebox::figures
