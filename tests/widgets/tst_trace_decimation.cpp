// decimate_min_max: the first/min/max/last reduction behind every trace, and
// BucketDecimator, the columns a live view keeps between frames, checked
// against the brute-force decimate_buckets.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <QtTest>

#include "widgets/trace_decimation.hpp"

using seedumi::decimate_min_max;
using seedumi::DecimatedColumn;

namespace {

// Row-major samples of `width` channels at 1 kHz starting at t = 0.
struct Series {
  std::size_t width = 1;
  std::vector<std::int64_t> t_ns;
  std::vector<float> values;
  void add(std::int64_t t, std::initializer_list<float> row) {
    t_ns.push_back(t);
    values.insert(values.end(), row);
  }
};

constexpr std::int64_t kMs = 1'000'000;

bool same_column(const DecimatedColumn& a, const DecimatedColumn& b) {
  return a.count == b.count && a.first == b.first && a.min == b.min && a.max == b.max &&
         a.last == b.last;
}

// One row as it arrived: `seq` orders rows of equal stamps the way they came.
struct ArrivedRow {
  std::int64_t t_ns;
  std::uint64_t seq;
  std::vector<float> values;
};

// decimate_buckets over the rows sorted by time (stably: equal stamps in arrival order).
std::vector<DecimatedColumn> reference_columns(std::vector<ArrivedRow> rows, std::size_t width,
                                               const seedumi::BucketDecimator& d) {
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ArrivedRow& a, const ArrivedRow& b) { return a.t_ns < b.t_ns; });
  std::vector<std::int64_t> t;
  std::vector<float> v;
  for (const ArrivedRow& r : rows) {
    t.push_back(r.t_ns);
    v.insert(v.end(), r.values.begin(), r.values.end());
  }
  return seedumi::decimate_buckets(t, v, width, d.bucketNs(), d.firstBucket(), d.columnCount());
}

}  // namespace

class TstTraceDecimation : public QObject {
  Q_OBJECT
 private slots:
  void returnsExactlyTheColumnCount() {
    Series s;
    for (int i = 0; i < 1000; ++i) s.add(i * kMs, {float(i)});
    for (const std::size_t columns :
         {std::size_t(1), std::size_t(7), std::size_t(333), std::size_t(1000), std::size_t(4096)}) {
      const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 1000 * kMs, columns);
      QCOMPARE(out.size(), columns);
      std::uint32_t total = 0;
      for (const auto& c : out) total += c.count;
      QCOMPARE(total, 1000u);  // every sample lands in exactly one column
    }
  }

  void emptyOrReversedWindowGivesNoColumns() {
    Series s;
    s.add(0, {1.f});
    QVERIFY(decimate_min_max(s.t_ns, s.values, 1, 0, 0, 10, 0).empty());
    QVERIFY(decimate_min_max(s.t_ns, s.values, 1, 0, 10, 10, 5).empty());
    QVERIFY(decimate_min_max(s.t_ns, s.values, 1, 0, 10, 0, 5).empty());
    const auto none = decimate_min_max({}, {}, 1, 0, 0, 100, 4);
    QCOMPARE(none.size(), std::size_t(4));
    for (const auto& c : none) QVERIFY(c.empty());
  }

  void firstMinMaxLastPerColumn() {
    // Two columns of 5 ms each; values chosen so first/min/max/last all differ.
    Series s;
    const float col0[] = {3.f, -2.f, 9.f, 1.f, 4.f};
    const float col1[] = {-7.f, 5.f, 0.5f, -8.f, 2.f};
    for (int i = 0; i < 5; ++i) s.add(i * kMs, {col0[i]});
    for (int i = 0; i < 5; ++i) s.add((5 + i) * kMs, {col1[i]});
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 10 * kMs, 2);
    QCOMPARE(out[0].count, 5u);
    QCOMPARE(out[0].first, 3.f);
    QCOMPARE(out[0].min, -2.f);
    QCOMPARE(out[0].max, 9.f);
    QCOMPARE(out[0].last, 4.f);
    QCOMPARE(out[1].first, -7.f);
    QCOMPARE(out[1].min, -8.f);
    QCOMPARE(out[1].max, 5.f);
    QCOMPARE(out[1].last, 2.f);
  }

  void singleSampleSpikeSurvives() {
    // 10 s at 1 kHz squeezed into 200 columns: 50 samples per column, one spike.
    Series s;
    for (int i = 0; i < 10'000; ++i) s.add(i * kMs, {i == 6543 ? 2.5f : 0.1f});
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 10'000 * kMs, 200);
    int spikes = 0;
    for (std::size_t c = 0; c < out.size(); ++c) {
      if (out[c].max == 2.5f) {
        ++spikes;
        QCOMPARE(c, std::size_t(6543 / 50));
        QCOMPARE(out[c].min, 0.1f);  // the column still shows the baseline too
      } else {
        QCOMPARE(out[c].max, 0.1f);
      }
    }
    QCOMPARE(spikes, 1);
  }

  void globalExtremesArePreserved() {
    std::mt19937 rng(42);
    std::normal_distribution<float> noise(0.f, 1.f);
    Series s;
    float lo = std::numeric_limits<float>::infinity();
    float hi = -lo;
    for (int i = 0; i < 5000; ++i) {
      const float v = noise(rng);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      s.add(i * kMs + (i % 3), {v});  // slightly irregular spacing
    }
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 5000 * kMs, 137);
    float out_lo = std::numeric_limits<float>::infinity();
    float out_hi = -out_lo;
    for (const auto& c : out) {
      if (c.empty()) continue;
      out_lo = std::min(out_lo, c.min);
      out_hi = std::max(out_hi, c.max);
      QVERIFY(c.min <= c.first && c.first <= c.max);
      QVERIFY(c.min <= c.last && c.last <= c.max);
    }
    QCOMPARE(out_lo, lo);
    QCOMPARE(out_hi, hi);
    // First of the window and last of the window are the series' own ends.
    QCOMPARE(out.front().first, s.values.front());
    QCOMPARE(out.back().last, s.values.back());
  }

  void picksTheRequestedChannelOfWideRows() {
    Series s;
    s.width = 3;
    for (int i = 0; i < 10; ++i) s.add(i * kMs, {float(i), float(100 + i), float(-i)});
    const auto out = decimate_min_max(s.t_ns, s.values, 3, 1, 0, 10 * kMs, 1);
    QCOMPARE(out[0].first, 100.f);
    QCOMPARE(out[0].last, 109.f);
    QCOMPARE(out[0].min, 100.f);
    QCOMPARE(out[0].max, 109.f);
  }

  void samplesOutsideTheWindowAreIgnored() {
    Series s;
    s.add(-5 * kMs, {1000.f});
    s.add(0, {1.f});
    s.add(5 * kMs, {2.f});
    s.add(10 * kMs, {-1000.f});  // end is exclusive
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 10 * kMs, 2);
    QCOMPARE(out[0].count, 1u);
    QCOMPARE(out[0].max, 1.f);
    QCOMPARE(out[1].count, 1u);
    QCOMPARE(out[1].min, 2.f);
  }

  void columnEdgesAreExact() {
    // Column i covers [i * 10 ms, (i + 1) * 10 ms): the sample at an edge opens the next column.
    Series s;
    s.add(0, {0.f});
    s.add(10 * kMs - 1, {1.f});
    s.add(10 * kMs, {2.f});
    s.add(30 * kMs - 1, {3.f});
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 30 * kMs, 3);
    QCOMPARE(out[0].count, 2u);
    QCOMPARE(out[0].last, 1.f);
    QCOMPARE(out[1].first, 2.f);
    QCOMPARE(out[1].count, 1u);
    QCOMPARE(out[2].last, 3.f);
  }

  void gapsStayEmptyAndNanIsSkipped() {
    Series s;
    s.add(0, {1.f});
    s.add(1 * kMs, {std::numeric_limits<float>::quiet_NaN()});
    s.add(2 * kMs, {-1.f});
    s.add(9 * kMs, {4.f});
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, 10 * kMs, 10);
    QCOMPARE(out[0].count, 1u);
    QVERIFY(out[1].empty());  // only a NaN there
    QCOMPARE(out[2].first, -1.f);
    for (int c = 3; c < 9; ++c) QVERIFY(out[std::size_t(c)].empty());
    QCOMPARE(out[9].last, 4.f);
  }

  void allChannelsAtOnceMatchesOneByOne() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(-2.f, 2.f);
    Series s;
    s.width = 5;
    std::int64_t t = 0;
    for (int i = 0; i < 3000; ++i) {
      t += 1 + static_cast<std::int64_t>(rng() % 2'000'000);  // irregular, sometimes sparse
      s.add(t, {value(rng), value(rng), value(rng), value(rng), value(rng)});
    }
    const std::int64_t begin = t / 5;
    const std::size_t n = 97;
    const auto all = seedumi::decimate_min_max_all(s.t_ns, s.values, 5, begin, t, n);
    QCOMPARE(all.size(), 5 * n);
    for (std::size_t ch = 0; ch < 5; ++ch) {
      const auto one = decimate_min_max(s.t_ns, s.values, 5, ch, begin, t, n);
      for (std::size_t c = 0; c < n; ++c) {
        const DecimatedColumn& a = all[ch * n + c];
        QCOMPARE(a.count, one[c].count);
        QCOMPARE(a.first, one[c].first);
        QCOMPARE(a.min, one[c].min);
        QCOMPARE(a.max, one[c].max);
        QCOMPARE(a.last, one[c].last);
      }
    }
    QVERIFY(seedumi::decimate_min_max_all(s.t_ns, s.values, 5, t, begin, n).empty());
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             seedumi::decimate_min_max_all(s.t_ns, s.values, 6, 0, t, n));
  }

  void hugeWindowsStayConsistent() {
    // A window of ~290 years in ns: span * columns overflows 64 bits, the long double path runs.
    Series s;
    const std::int64_t end = std::numeric_limits<std::int64_t>::max() / 1000 * 999;
    for (int i = 0; i < 100; ++i) s.add(end / 100 * i + end / 200, {float(i)});  // mid-slot
    const auto out = decimate_min_max(s.t_ns, s.values, 1, 0, 0, end, 10);
    std::uint32_t total = 0;
    for (std::size_t c = 0; c < out.size(); ++c) {
      total += out[c].count;
      if (!out[c].empty()) QCOMPARE(out[c].first, float(c * 10));
    }
    QCOMPARE(total, 100u);
  }

  void bucketsFloorNegativeTimes() {
    QCOMPARE(seedumi::bucket_of(0, 10), std::int64_t(0));
    QCOMPARE(seedumi::bucket_of(9, 10), std::int64_t(0));
    QCOMPARE(seedumi::bucket_of(10, 10), std::int64_t(1));
    QCOMPARE(seedumi::bucket_of(-1, 10), std::int64_t(-1));
    QCOMPARE(seedumi::bucket_of(-10, 10), std::int64_t(-1));
    QCOMPARE(seedumi::bucket_of(-11, 10), std::int64_t(-2));
  }

  void alignedBucketsMatchTheWindowedDecimation() {
    // When the window is a whole number of buckets, both reductions cut the same columns.
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> value(-1.f, 1.f);
    Series s;
    s.width = 3;
    for (std::int64_t t = -5000 * kMs; t < 5000 * kMs; t += 1 + std::int64_t(rng() % (3 * kMs))) {
      s.add(t, {value(rng), value(rng), value(rng)});
    }
    const std::int64_t bucket_ns = 7 * kMs;
    const std::int64_t first = -300;
    const std::size_t n = 500;
    const auto buckets = seedumi::decimate_buckets(s.t_ns, s.values, 3, bucket_ns, first, n);
    const auto windowed = seedumi::decimate_min_max_all(s.t_ns, s.values, 3, first * bucket_ns,
                                                        (first + std::int64_t(n)) * bucket_ns, n);
    QCOMPARE(buckets.size(), windowed.size());
    std::uint32_t total = 0;
    for (std::size_t i = 0; i < buckets.size(); ++i) {
      QVERIFY2(same_column(buckets[i], windowed[i]), qPrintable(QString::number(i)));
      total += buckets[i].count;
    }
    QVERIFY(total > 3000u);  // the data really fell into the buckets
  }

  void incrementalColumnsEqualAFullRecomputation() {
    // A live stream fed the way TraceView feeds it: batches of rows of irregular
    // period with gaps and NaNs, the window sliding by 0 to more than its width,
    // rows of the still-open last bucket arriving out of order, rows stamped past
    // the last bucket held back until it moves there, and resizes (a new column
    // count or bucket width: recomputed from the retained rows). After every step
    // the kept columns must equal decimate_buckets over everything that arrived.
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> value(-3.f, 3.f);
    constexpr std::size_t kWidth = 4;
    std::size_t n = 120;
    std::int64_t bucket_ns = 5 * kMs;
    std::int64_t now = 1000 * kMs;
    seedumi::BucketDecimator d;
    d.reset(kWidth, n, bucket_ns, seedumi::bucket_of(now, bucket_ns));
    std::vector<ArrivedRow> arrived;  // what the decimator has been given
    std::vector<ArrivedRow> pending;  // stamped past the last bucket, held back
    std::uint64_t seq = 0;
    std::int64_t next_t = now - 400 * kMs;
    int out_of_order_batches = 0;
    int slides_past_the_window = 0;
    const auto feed = [&](std::vector<ArrivedRow> rows) {
      std::vector<std::int64_t> t;
      std::vector<float> v;
      for (ArrivedRow& r : rows) {
        r.seq = seq++;
        t.push_back(r.t_ns);
        v.insert(v.end(), r.values.begin(), r.values.end());
        arrived.push_back(std::move(r));
      }
      d.addRows(t, v, kWidth);
    };
    const auto release_pending = [&] {
      std::vector<ArrivedRow> ready;
      std::vector<ArrivedRow> later;
      for (ArrivedRow& r : pending) {
        (seedumi::bucket_of(r.t_ns, bucket_ns) <= d.lastBucket() ? ready : later)
            .push_back(std::move(r));
      }
      pending = std::move(later);
      feed(std::move(ready));
    };
    for (int step = 0; step < 600; ++step) {
      // New rows up to a little past now.
      std::vector<ArrivedRow> batch;
      const std::int64_t until = now + std::int64_t(rng() % (3 * kMs));
      while (next_t < until) {
        ArrivedRow r{next_t, 0, {}};
        for (std::size_t c = 0; c < kWidth; ++c) {
          r.values.push_back(rng() % 50 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                             : value(rng));
        }
        batch.push_back(std::move(r));
        next_t += rng() % 40 == 0 ? std::int64_t(rng() % (80 * kMs))  // a gap
                                  : std::int64_t(rng() % (2 * kMs));  // may repeat a stamp
      }
      std::vector<ArrivedRow> now_rows;
      for (ArrivedRow& r : batch) {
        (seedumi::bucket_of(r.t_ns, bucket_ns) <= d.lastBucket() ? now_rows : pending)
            .push_back(std::move(r));
      }
      // The open last bucket's rows in shuffled order.
      const auto open = std::stable_partition(now_rows.begin(), now_rows.end(), [&](auto& r) {
        return seedumi::bucket_of(r.t_ns, bucket_ns) < d.lastBucket();
      });
      if (now_rows.end() - open > 2) {
        std::shuffle(open, now_rows.end(), rng);
        ++out_of_order_batches;
      }
      feed(std::move(now_rows));
      if (step % 150 == 149) {
        // Resize: other columns and buckets, recomputed from every row still retained.
        n = 60 + rng() % 200;
        bucket_ns = std::int64_t(1 + rng() % 9) * kMs + std::int64_t(rng() % 1000);
        d.reset(kWidth, n, bucket_ns, seedumi::bucket_of(now, bucket_ns));
        std::vector<ArrivedRow> again = std::move(arrived);
        for (ArrivedRow& r : pending) again.push_back(std::move(r));
        pending.clear();
        arrived.clear();
        std::stable_sort(again.begin(), again.end(),
                         [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
        std::vector<ArrivedRow> in_reach;
        for (ArrivedRow& r : again) {
          (seedumi::bucket_of(r.t_ns, bucket_ns) <= d.lastBucket() ? in_reach : pending)
              .push_back(std::move(r));
        }
        feed(std::move(in_reach));
      }
      // Slide: mostly a frame's worth, sometimes not at all, sometimes past the window.
      const auto kind = static_cast<std::uint32_t>(rng() % 20);
      const std::int64_t advance_ns = kind == 0   ? 0
                                      : kind == 1 ? std::int64_t(n + 5) * bucket_ns
                                                  : std::int64_t(rng() % (25 * kMs));
      if (kind == 1) ++slides_past_the_window;
      now += advance_ns;
      next_t = std::max(next_t, now - 50 * kMs);
      d.advanceTo(seedumi::bucket_of(now, bucket_ns));
      release_pending();
      // Rows that left the window are gone for good, as in the view.
      std::erase_if(arrived, [&](const ArrivedRow& r) {
        return seedumi::bucket_of(r.t_ns, bucket_ns) < d.firstBucket();
      });

      std::vector<DecimatedColumn> kept;
      d.copyColumns(kept);
      const auto want = reference_columns(arrived, kWidth, d);
      QCOMPARE(kept.size(), want.size());
      for (std::size_t i = 0; i < kept.size(); ++i) {
        if (!same_column(kept[i], want[i])) {
          QFAIL(qPrintable(QStringLiteral("step %1, column %2 of channel %3: count %4 vs %5")
                               .arg(step)
                               .arg(i % n)
                               .arg(i / n)
                               .arg(kept[i].count)
                               .arg(want[i].count)));
        }
      }
    }
    QVERIFY(out_of_order_batches > 20);
    QVERIFY(slides_past_the_window > 5);
  }

  void slidingBackEmptiesTheColumns() {
    seedumi::BucketDecimator d;
    d.reset(1, 10, 1 * kMs, 100);
    const std::vector<std::int64_t> t{95 * kMs};
    const std::vector<float> v{1.f};
    d.addRows(t, v, 1);
    std::vector<DecimatedColumn> out;
    d.copyColumns(out);
    QCOMPARE(out[4].count, 1u);  // bucket 95 of [91, 100]
    d.advanceTo(99);             // a clock that went back
    d.copyColumns(out);
    for (const auto& c : out) QVERIFY(c.empty());
    QCOMPARE(d.firstBucket(), std::int64_t(90));
  }

  void badArgumentsThrow() {
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, seedumi::BucketDecimator().reset(1, 0, 1, 0));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, seedumi::BucketDecimator().reset(1, 4, 0, 0));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, seedumi::decimate_buckets({}, {}, 1, 0, 0, 4));
    Series s;
    s.add(0, {1.f});
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             decimate_min_max(s.t_ns, s.values, 1, 1, 0, 10, 2));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument,
                             decimate_min_max(s.t_ns, s.values, 2, 0, 0, 10, 2));
  }
};

QTEST_APPLESS_MAIN(TstTraceDecimation)
#include "tst_trace_decimation.moc"
