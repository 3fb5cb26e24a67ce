#include "sph/verification/verification.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>

#include "sph/output.hpp"

namespace sph::verification {

bool CaseResult::passed() const {
  for (const auto& c : checks)
    if (!c.passed) return false;
  return !checks.empty();
}

Check check_at_most(std::string name, double value, double bound, std::string why) {
  return {std::move(name), value, "<=", bound, value <= bound, std::move(why)};
}
Check check_at_least(std::string name, double value, double bound, std::string why) {
  return {std::move(name), value, ">=", bound, value >= bound, std::move(why)};
}

bool run_cases(const std::vector<const VerificationCase*>& selected, const CaseContext& context) {
  namespace fs = std::filesystem;
  fs::create_directories(context.out_dir);
  nlohmann::json report = nlohmann::json::array();
  bool all = true;
  std::printf("%-28s %-64s %12s %4s %12s  %s\n", "case", "check", "value", "", "bound", "result");
  for (const VerificationCase* vc : selected) {
    CaseContext ctx = context;
    ctx.out_dir = context.out_dir / vc->name;
    const auto start = std::chrono::steady_clock::now();
    CaseResult r;
    try {
      r = vc->run(ctx);
    } catch (const std::exception& e) {
      r.checks.push_back({"ran without error", 0.0, "==", 1.0, false, e.what()});
    }
    r.name = vc->name;
    r.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json checks = nlohmann::json::array();
    for (const auto& c : r.checks) {
      std::printf("%-28s %-64s %12.5g %4s %12.5g  %s\n", vc->name.c_str(), c.name.c_str(), c.value,
                  c.relation.c_str(), c.bound, c.passed ? "pass" : "FAIL");
      checks.push_back({{"name", c.name},
                        {"value", c.value},
                        {"relation", c.relation},
                        {"bound", c.bound},
                        {"passed", c.passed},
                        {"why", c.why}});
    }
    std::fflush(stdout);
    all = all && r.passed();
    report.push_back({{"case", vc->name},
                      {"passed", r.passed()},
                      {"wall_seconds", r.wall_seconds},
                      {"checks", checks},
                      {"details", r.details}});
  }
  std::printf("%s\n", all ? "all checks passed" : "SOME CHECKS FAILED");
  write_file_atomically(context.out_dir / "verify.json",
                        nlohmann::json{{"passed", all}, {"cases", report}}.dump(2) + "\n");
  return all;
}

}  // namespace sph::verification
