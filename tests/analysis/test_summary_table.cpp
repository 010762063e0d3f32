// Study summaries (summary.csv of `shakebox study`) read and compared case by
// case (analysis/summary_table.h), on tables written here.
#include <gtest/gtest.h>

#include "analysis/error.h"
#include "analysis/summary_table.h"
#include "tests/common/temp_dir.h"

namespace shakebox::analysis {
namespace {

const std::string kHeader =
    "case,box.frequency_hz,runs,failed,peak_flux_n,peak_flux_mean,peak_flux_sd,peak_flux_sem,"
    "peak_flux_ci_low,peak_flux_ci_high\n";

std::string row(const std::string& name, const std::string& f, const std::string& n,
                const std::string& mean, const std::string& sem) {
  return name + "," + f + "," + n + ",0," + n + "," + mean + ",0," + sem + ",0,0\n";
}

TEST(SummaryTable, RecognisesAndReadsAStudySummary) {
  const testing::TempDir t("shakebox_summary_");
  const auto path = t.write("summary.csv", kHeader + row("\"f=2.8, w=40\"", "2.8", "3", "10", "1"));
  EXPECT_TRUE(isSummaryCsv(path.string()));
  const SummaryTable s = readSummaryCsv(path.string());
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0], "f=2.8, w=40");  // a quoted case name with a comma
  EXPECT_FALSE(isSummaryCsv(t.write("flux.csv", "height_cm,phi\n1,2\n").string()));
  EXPECT_FALSE(isSummaryCsv((t.path() / "absent.csv").string()));
}

TEST(SummaryTable, BadTablesNameFileAndLine) {
  const testing::TempDir t("shakebox_summary_");
  const auto short_row = t.write("a.csv", kHeader + "c1,2.8,3\n");
  try {
    readSummaryCsv(short_row.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.csv: line 2 has 3 cells, the header 10"),
              std::string::npos)
        << e.what();
  }
  const auto repeated =
      t.write("b.csv", kHeader + row("c1", "2.8", "3", "1", "1") + row("c1", "2.8", "3", "1", "1"));
  EXPECT_THROW(readSummaryCsv(repeated.string()), Error);
  const auto bad = t.write("c.csv", kHeader + row("c1", "2.8", "3", "ten", "1"));
  const SummaryTable s = readSummaryCsv(bad.string());
  EXPECT_THROW(compareSummaries(s, s, {}), Error);
}

TEST(SummaryTable, MeansAreJudgedWithTheirStandardErrors) {
  const testing::TempDir t("shakebox_summary_");
  const SummaryTable e = readSummaryCsv(t.write("e.csv", kHeader + row("a", "2.6", "3", "10", "1") +
                                                             row("b", "3.0", "3", "30", "1") +
                                                             row("c", "3.2", "1", "31", ""))
                                            .string());
  const SummaryTable a = readSummaryCsv(t.write("a.csv", kHeader + row("a", "2.6", "4", "11", "1") +
                                                             row("b", "3.0", "4", "40", "1") +
                                                             row("c", "3.2", "1", "50", ""))
                                            .string());
  const NumbersComparison c = compareSummaries(e, a, {});
  ASSERT_EQ(c.quantities.size(), 3u);
  EXPECT_EQ(c.quantities[0].name, "peak_flux [a]");
  EXPECT_EQ(c.quantities[0].agreement, Agreement::Consistent);
  EXPECT_EQ(c.quantities[0].note, "mean +- standard error over 3 and 4 runs");
  EXPECT_EQ(c.quantities[1].agreement, Agreement::Moved);
  EXPECT_EQ(c.quantities[2].agreement, Agreement::NotJudged);  // one run: no standard error
  ASSERT_EQ(c.moved().size(), 1u);
  EXPECT_EQ(c.moved()[0], "peak_flux [b] (+7.1 sigma)");
}

TEST(SummaryTable, CensoredWaitingTimesAndMissingCases) {
  const testing::TempDir t("shakebox_summary_");
  const std::string header =
      "case,runs,failed,waiting_s_n,waiting_s_mean,waiting_s_sd,waiting_s_sem,waiting_s_ci_low,"
      "waiting_s_ci_high,waiting_s_censored,waiting_s_km_median,waiting_s_km_ci_low,"
      "waiting_s_km_ci_high,waiting_s_risen_fraction,waiting_s_risen_ci_low,"
      "waiting_s_risen_ci_high\n";
  const SummaryTable e = readSummaryCsv(
      t.write("e.csv", header + "r2,8,0,8,,,,,,2,12.5,9,inf,0.75,0.41,0.93\n").string());
  const SummaryTable a =
      readSummaryCsv(t.write("a.csv", header + "r2,8,0,8,,,,,,1,11,8,20,0.875,0.53,0.98\n"
                                               "r3,8,0,8,5,1,0.4,4,6,0,5,4,6,1,0.68,1\n")
                         .string());
  const NumbersComparison c = compareSummaries(e, a, {});
  ASSERT_EQ(c.quantities.size(), 4u);
  EXPECT_EQ(c.quantities[0].name, "waiting_s [r2]");
  EXPECT_EQ(c.quantities[0].agreement, Agreement::NotJudged);
  EXPECT_NE(c.quantities[0].note.find("censored"), std::string::npos);
  EXPECT_EQ(c.quantities[1].name, "waiting_s_km_median [r2]");
  EXPECT_EQ(c.quantities[1].agreement, Agreement::NotJudged);
  EXPECT_NE(c.quantities[1].note.find("[9, inf]"), std::string::npos) << c.quantities[1].note;
  EXPECT_EQ(c.quantities[2].name, "waiting_s_risen_fraction [r2]");
  EXPECT_EQ(c.quantities[3].name, "case r3");
  EXPECT_EQ(c.quantities[3].agreement, Agreement::OneSided);
  EXPECT_FALSE(c.passed());
}

}  // namespace
}  // namespace shakebox::analysis
