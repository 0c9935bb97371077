// The exposition renderer of GET /metrics (server/metrics.h): the exact text of counters, gauges
// and histograms, label escaping, cumulative buckets with `le` on the bucket bounds, and counts
// that stay exact under concurrent updates. The grammar of the served text is checked from the
// outside by tests/server/test_metrics.py.
#include "server/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace lass::server::metrics {
namespace {

TEST(Metrics, CounterWithLabelsRendersHelpTypeAndSeriesInLabelOrder) {
  Registry r;
  Family& f = r.counter("x_total", "Things done", {"kind", "code"});
  f.inc({"b", "200"});
  f.inc({"a", "404"}, 2);
  f.inc({"b", "200"});
  EXPECT_EQ(r.render(),
            "# HELP x_total Things done\n"
            "# TYPE x_total counter\n"
            "x_total{kind=\"a\",code=\"404\"} 2\n"
            "x_total{kind=\"b\",code=\"200\"} 2\n");
}

TEST(Metrics, AFamilyWithoutLabelsRendersZeroFromTheStart) {
  Registry r;
  r.gauge("g", "A gauge");
  r.counter("c_total", "Labelled", {"l"});  // no series until used
  EXPECT_EQ(r.render(),
            "# HELP g A gauge\n# TYPE g gauge\ng 0\n"
            "# HELP c_total Labelled\n# TYPE c_total counter\n");
}

TEST(Metrics, LabelValuesAndHelpAreEscaped) {
  EXPECT_EQ(escape_label("a\\b\"c\nd"), "a\\\\b\\\"c\\nd");
  EXPECT_EQ(escape_label("/api/runs/{id}"), "/api/runs/{id}");
  Registry r;
  r.gauge("g", "back\\slash \"quoted\"\nnext", {"v"}).set({"x\"\n\\"}, 1);
  EXPECT_EQ(r.render(),
            "# HELP g back\\\\slash \"quoted\"\\nnext\n# TYPE g gauge\n"
            "g{v=\"x\\\"\\n\\\\\"} 1\n");
}

TEST(Metrics, HistogramBucketsAreCumulativeWithInfEqualToCount) {
  Registry r;
  Family& h = r.histogram("d_seconds", "Durations", {"route"}, {0.25, 1, 10});
  for (double x : {0.125, 0.25, 0.5, 1.0, 3.0, 20.0}) h.observe({"/a"}, x);
  EXPECT_EQ(r.render(),
            "# HELP d_seconds Durations\n# TYPE d_seconds histogram\n"
            "d_seconds_bucket{route=\"/a\",le=\"0.25\"} 2\n"  // le is inclusive: 0.25 is in it
            "d_seconds_bucket{route=\"/a\",le=\"1\"} 4\n"
            "d_seconds_bucket{route=\"/a\",le=\"10\"} 5\n"
            "d_seconds_bucket{route=\"/a\",le=\"+Inf\"} 6\n"
            "d_seconds_sum{route=\"/a\"} 24.875\n"
            "d_seconds_count{route=\"/a\"} 6\n");
}

TEST(Metrics, AHistogramWithoutLabelsHasOnlyLeOnItsBuckets) {
  Registry r;
  r.histogram("w_seconds", "Writes", {}, {0.5}).observe(0.25);
  EXPECT_EQ(r.render(),
            "# HELP w_seconds Writes\n# TYPE w_seconds histogram\n"
            "w_seconds_bucket{le=\"0.5\"} 1\nw_seconds_bucket{le=\"+Inf\"} 1\n"
            "w_seconds_sum 0.25\nw_seconds_count 1\n");
}

TEST(Metrics, ValuesAreSpelledForTheExposition) {
  EXPECT_EQ(format_value(3), "3");
  EXPECT_EQ(format_value(0.005), "0.005");
  EXPECT_EQ(format_value(1e21), "1e+21");
  EXPECT_EQ(format_value(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(format_value(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(format_value(std::nan("")), "NaN");
}

TEST(Metrics, AWrongNumberOfLabelValuesIsAProgrammingError) {
  Registry r;
  Family& f = r.counter("c_total", "C", {"a", "b"});
  EXPECT_THROW(f.inc({"only one"}), std::logic_error);
}

TEST(Metrics, ConcurrentIncrementsAreAllCounted) {
  Registry r;
  Family& f = r.counter("c_total", "C", {"t"});
  Family& h = r.histogram("h", "H", {}, seconds_buckets());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 10000; ++i) {
        f.inc({"same"});
        h.observe(0.001);
      }
    });
  for (auto& t : threads) t.join();
  const std::string text = r.render();
  EXPECT_NE(text.find("c_total{t=\"same\"} 40000\n"), std::string::npos) << text;
  EXPECT_NE(text.find("h_count 40000\n"), std::string::npos) << text;
  EXPECT_NE(text.find("h_bucket{le=\"0.005\"} 40000\n"), std::string::npos) << text;
}

TEST(Metrics, TheProcessReadsItsOwnStats) {
  const ProcessStats p = process_stats();
  EXPECT_GT(p.resident_memory_bytes, 1e6);
  EXPECT_GE(p.open_fds, 3);  // stdin, stdout, stderr at least
  EXPECT_GT(p.start_time_seconds, 1.5e9);
}

}  // namespace
}  // namespace lass::server::metrics
