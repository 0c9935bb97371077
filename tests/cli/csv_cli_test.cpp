// `lass run --csv` and `lass sweep --csv` (api/csv_writer.h): every number reads back as the very
// double the JSON output holds, and text fields are RFC 4180 fields.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli/run_command.h"

namespace {

using lass::testing_cli::run_lass;
using nlohmann::json;

// The rows of a CSV whose fields hold no separators (the run CSV: numbers and short names).
std::vector<std::vector<std::string>> read_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) row.push_back(f);
    if (!line.empty() && line.back() == ',') row.emplace_back();
    rows.push_back(row);
  }
  return rows;
}

TEST(CsvCli, RunCsvNumbersEqualTheJsonSamplesBitForBit) {
  const std::string csv = ::testing::TempDir() + "/csv_run_" + std::to_string(::getpid()) + ".csv";
  const auto r = run_lass("run - --csv " + csv, "{}");
  ASSERT_EQ(r.status, 0) << r.err;
  const json samples = json::parse(r.out)["samples"];
  const auto rows = read_rows(csv);
  ASSERT_EQ(rows.size(), samples.size() + 1);
  const auto& header = rows[0];
  std::size_t numbers = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ASSERT_EQ(rows[i + 1].size(), header.size()) << "row " << i;
    for (std::size_t k = 0; k < header.size(); ++k) {
      const json& v = samples[i][header[k]];
      const std::string& field = rows[i + 1][k];
      if (v.is_number()) {
        ASSERT_EQ(std::strtod(field.c_str(), nullptr), v.get<double>())
            << header[k] << " " << field;
        ++numbers;
      } else if (v.is_string()) {
        EXPECT_EQ(field, v.get<std::string>());
      } else {
        EXPECT_EQ(field, "") << header[k];  // null: a non-finite number
      }
    }
  }
  EXPECT_GT(numbers, samples.size() * 10);
}

TEST(CsvCli, SweepCsvRowsEqualTheJsonRows) {
  const std::string base = ::testing::TempDir() + "/csv_sweep_" + std::to_string(::getpid());
  ASSERT_EQ(run_lass("scenario abort-launch-site").status, 0);
  std::ofstream(base + ".json") << run_lass("scenario abort-launch-site").out;
  const auto r =
      run_lass("sweep " + base + ".json --from 100 --to 130 --step 10 --csv " + base + ".csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const json rows = json::parse(r.out)["rows"];
  std::ifstream in(base + ".csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "abort_time_s,outcome,range_to_site_nmi,terminal_altitude_ft,max_accel_g,max_q_psf,"
            "max_alpha_deg,mode_flown,site_name,cause,margin,outcome_reason");
  // RFC 4180: a cell holding a comma or a quote is quoted, its quotes doubled.
  auto cells = [](const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"')
        out.back() += '"', ++i;
      else if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        out.emplace_back();
      else
        out.back() += c;
    }
    return out;
  };
  std::size_t n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    ASSERT_LT(n, rows.size());
    const json& row = rows[n];
    const std::vector<std::string> f = cells(line);
    ASSERT_EQ(f.size(), 12u) << line;
    EXPECT_EQ(std::strtod(f[0].c_str(), nullptr), row["abort_time_s"].get<double>());
    EXPECT_EQ(f[1], row["outcome"].get<std::string>());
    // A case without a terminal state is null in JSON and an empty cell in the CSV.
    for (const auto& [col, key] :
         {std::pair{2, "range_to_site_nmi"}, std::pair{3, "terminal_altitude_ft"}}) {
      const std::string& cell = f[static_cast<std::size_t>(col)];
      if (row[key].is_null())
        EXPECT_EQ(cell, "") << key;
      else
        EXPECT_EQ(std::strtod(cell.c_str(), nullptr), row[key].get<double>()) << key;
    }
    EXPECT_EQ(f[7], row["mode_flown"].get<std::string>());
    EXPECT_EQ(f[8], row["site_name"].is_null() ? "" : row["site_name"].get<std::string>());
    EXPECT_EQ(f[9], row["cause"].get<std::string>());
    EXPECT_EQ(std::strtod(f[10].c_str(), nullptr), row["margin"].get<double>());
    EXPECT_EQ(f[11], row["outcome_reason"].get<std::string>());
  }
  EXPECT_EQ(n, rows.size());
}

}  // namespace
