// pavtrainer report: a self-contained HTML page of a session or a folder of sessions (trainer/report/,
// docs/report.md).
#include "trainer/report/report.hpp"

#include <cstdio>

#include "trainer/cli/common.hpp"

namespace pav::cli {

Command addReportCommand(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* c = app.add_subcommand("report", "a self-contained HTML page of a session or a folder of sessions");
  c->add_option("input", *input, "a session JSON, or a folder (a batch, safety --json outputs)")->required();
  c->add_option("--out", *out, "folder for index.html (created if missing; its index.html is replaced)")
      ->required();
  return {c, [input, out] {
            const std::string page = report::writeReport(*input, *out);
            std::printf("report       %s\n", page.c_str());
            return 0;
          }};
}

}  // namespace pav::cli
