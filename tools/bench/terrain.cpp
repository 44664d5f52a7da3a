// Speed of the terrain queries the step and the observation use: surface height, the O(1)
// height-range cull, and the 275-point height scan of a batch of bases, on a level-3 rough field.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "terrain/height_scan.h"
#include "terrain/layout.h"

namespace {

const sim::Heightfield& field() {
  static const sim::Heightfield f = terrain::make_field(terrain::LayoutParams{}, {terrain::TerrainType::Rough, 3}, 1);
  return f;
}

// random points within 60 m of the spawn
std::vector<double> points(std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> U(-60.0, 60.0);
  std::vector<double> p(2 * n);
  for (auto& x : p) x = U(rng);
  return p;
}

void BM_Height(benchmark::State& st) {
  const auto& f = field();
  const auto p = points(4096);
  for (auto _ : st) {
    double s = 0.0;
    for (std::size_t k = 0; k < 4096; ++k) s += f.height(p[2 * k], p[2 * k + 1]);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(st.iterations() * 4096);
}
BENCHMARK(BM_Height);

void BM_HeightFloat(benchmark::State& st) {
  const auto& f = field();
  const auto p = points(4096);
  std::vector<float> q(p.begin(), p.end());
  for (auto _ : st) {
    float s = 0.0f;
    for (std::size_t k = 0; k < 4096; ++k) s += f.height(q[2 * k], q[2 * k + 1]);
    benchmark::DoNotOptimize(s);
  }
  st.SetItemsProcessed(st.iterations() * 4096);
}
BENCHMARK(BM_HeightFloat);

// a foot-sized box (0.1 m) and a body-sized box (0.6 m)
void BM_MayBeWithin(benchmark::State& st) {
  const auto& f = field();
  const auto p = points(4096);
  const double w = st.range(0) / 100.0;
  for (auto _ : st) {
    int n = 0;
    for (std::size_t k = 0; k < 4096; ++k) n += f.may_be_within(p[2 * k], p[2 * k + 1], p[2 * k] + w, p[2 * k + 1] + w, 0.08, 0.01);
    benchmark::DoNotOptimize(n);
  }
  st.SetItemsProcessed(st.iterations() * 4096);
}
BENCHMARK(BM_MayBeWithin)->Arg(10)->Arg(60);

// 4096 envs, one field each (all the same here), yaw-aligned 275-point scans
void BM_HeightScanBatch(benchmark::State& st) {
  const std::size_t n = 4096;
  const auto& f = field();
  const auto p = points(n);
  std::vector<const sim::Heightfield*> fields(n, &f);
  std::vector<double> pos(3 * n), yaw(n);
  for (std::size_t e = 0; e < n; ++e) {
    pos[3 * e] = p[2 * e];
    pos[3 * e + 1] = p[2 * e + 1];
    pos[3 * e + 2] = 0.6;
    yaw[e] = 0.001 * double(e);
  }
  const terrain::HeightScan scan;
  std::vector<float> out(n * scan.num_points());
  for (auto _ : st) {
    scan.scan_batch(fields.data(), pos.data(), yaw.data(), n, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * n);  // items = env scans
}
BENCHMARK(BM_HeightScanBatch)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
