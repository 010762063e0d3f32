#include "app/suggest.h"

#include <algorithm>
#include <numeric>

namespace shakebox::app {

std::size_t editDistance(const std::string& a, const std::string& b) {
  // Optimal string alignment distance, three rows.
  std::vector<std::size_t> before(b.size() + 1), last(b.size() + 1), row(b.size() + 1);
  std::iota(last.begin(), last.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({last[j] + 1, row[j - 1] + 1, last[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        row[j] = std::min(row[j], before[j - 2] + 1);
    }
    before = last;
    last = row;
  }
  return last[b.size()];
}

std::string unknownSubcommand(CLI::App& app, const std::vector<std::string>& args) {
  CLI::App* current = &app;
  std::string path = "shakebox";
  for (const std::string& word : args) {
    if (word.empty() || word[0] == '-') return "";  // options: CLI11's business
    const std::vector<CLI::App*> subcommands = current->get_subcommands({});
    if (subcommands.empty() || current->get_require_subcommand_min() == 0) return "";
    CLI::App* next = nullptr;
    for (CLI::App* s : subcommands)
      if (s->check_name(word)) next = s;
    if (next != nullptr) {
      current = next;
      path += " " + word;
      continue;
    }
    std::string names, best;
    std::size_t best_distance = std::string::npos;
    for (CLI::App* s : subcommands) {
      const std::string& name = s->get_name();
      names += (names.empty() ? "" : ", ") + name;
      const std::size_t d = editDistance(word, name);
      if (d < best_distance) {
        best_distance = d;
        best = name;
      }
    }
    std::string message = "unknown command '" + word + "' for '" + path + "'";
    // A suggestion only when it is close: at most a third of the word wrong.
    if (best_distance <= std::max<std::size_t>(1, word.size() / 3))
      message += "; did you mean '" + best + "'?";
    return message + " (commands: " + names + ")";
  }
  return "";
}

}  // namespace shakebox::app
