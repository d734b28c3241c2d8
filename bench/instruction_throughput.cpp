// Throughput of the AVX-512 instructions that bound the SIMD contact batch (issue 15's "cycles per contact
// against the operation count"): nanoseconds per instruction for 8-wide double divide, square root, add,
// multiply and gather, each as 8 independent dependency chains so that the number is a throughput, not a
// latency, timed in the thread's CPU time. A stand-alone program, not part of the build:
//
//   g++ -O3 -mavx512f bench/instruction_throughput.cpp -o /tmp/instruction_throughput && /tmp/instruction_throughput
//
// The clock comes first, from a chain of dependent integer adds (one cycle each on any x86-64 core): this VM
// has no hardware counters and /proc/cpuinfo shows the nominal, not the boost, frequency. Cycles per
// instruction = nanoseconds x GHz. Then the two ways of the pair loop to load 8 records (gathers, or loads
// and a transpose). bench/RESULTS.md records what it printed.
#include <immintrin.h>

#include <time.h>

#include <cstdint>
#include <cstdio>
#include <vector>

namespace {

constexpr int chains = 8;
constexpr long repetitions = 20'000'000;

// This thread's CPU time: the time it was descheduled on a shared machine does not count.
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

template <class Op>
double nanoseconds_per_instruction(Op op) {
  __m512d v[chains];
  for (int c = 0; c < chains; ++c) v[c] = _mm512_set1_pd(1.0 + 1e-3 * c);
  const double start = thread_seconds();
  for (long r = 0; r < repetitions; ++r)
    for (int c = 0; c < chains; ++c) v[c] = op(v[c]);
  const double stop = thread_seconds();
  double sink = 0.0;
  for (int c = 0; c < chains; ++c) sink += _mm512_reduce_add_pd(v[c]);
  std::fprintf(stderr, "%s", sink == 12345.678 ? "!" : "");  // keeps the chains alive
  return 1e9 * (stop - start) / (double(repetitions) * chains);
}

// Nanoseconds per cycle: 8 dependent adds per iteration; the loop's own counter runs beside them.
double nanoseconds_per_cycle() {
  long x = 0;
  const long y = 1;
  const long adds = 400'000'000;
  const double start = thread_seconds();
  for (long r = 0; r < adds; r += 8)
    asm volatile("add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\t"
                 "add %1, %0\n\tadd %1, %0\n\tadd %1, %0\n\tadd %1, %0"
                 : "+r"(x)
                 : "r"(y));
  const double stop = thread_seconds();
  std::fprintf(stderr, "%s", x == 12345 ? "!" : "");
  return 1e9 * (stop - start) / double(adds);
}

// The pair loop's two ways to bring 8 records of F doubles at random indices into F vectors (lane w =
// record w): one gather per field, or 8 masked loads and an 8 x 8 transpose (src/core/pair_avx512.cpp,
// load_records). Nanoseconds per 8 records, for 3 (a Vec3) and 8 fields, over tables from L1 to memory.
void transpose8(__m512d r[8]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = _mm512_unpacklo_pd(r[k], r[k + 1]);
    t[k + 1] = _mm512_unpackhi_pd(r[k], r[k + 1]);
  }
  const __m512i low = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13),
                high = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int k = 0; k < 8; k += 4) {
    u[k] = _mm512_permutex2var_pd(t[k], low, t[k + 2]);
    u[k + 1] = _mm512_permutex2var_pd(t[k + 1], low, t[k + 3]);
    u[k + 2] = _mm512_permutex2var_pd(t[k], high, t[k + 2]);
    u[k + 3] = _mm512_permutex2var_pd(t[k + 1], high, t[k + 3]);
  }
  for (int k = 0; k < 4; ++k) {
    r[k] = _mm512_shuffle_f64x2(u[k], u[k + 4], 0x44);
    r[k + 4] = _mm512_shuffle_f64x2(u[k], u[k + 4], 0xEE);
  }
}

template <int Fields>
void compare_records(std::size_t records) {
  std::vector<double> table(Fields * records + 8);
  for (std::size_t i = 0; i < table.size(); ++i)
    table[i] = double(i);
  std::vector<std::uint32_t> offset(1 << 16);
  std::uint64_t state = 1;
  for (auto& o : offset) { // a fixed linear congruential sequence of record indices
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    o = static_cast<std::uint32_t>((state >> 33) % records) * Fields;
  }
  constexpr long batches = 2'500'000;
  constexpr __mmask8 mask = (1u << Fields) - 1u;
  __m512d sum[Fields];
  for (auto& v : sum)
    v = _mm512_setzero_pd();
  const double t0 = thread_seconds();
  for (long b = 0; b < batches; ++b) {
    const std::uint32_t* o = offset.data() + ((b * 8) & 0xffff);
    __m512d r[8];
    for (int w = 0; w < 8; ++w)
      r[w] = _mm512_maskz_loadu_pd(mask, table.data() + o[w]);
    transpose8(r);
    for (int f = 0; f < Fields; ++f)
      sum[f] = _mm512_add_pd(sum[f], r[f]);
  }
  const double t1 = thread_seconds();
  for (long b = 0; b < batches; ++b) {
    const __m256i o =
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(offset.data() + ((b * 8) & 0xffff)));
    for (int f = 0; f < Fields; ++f)
      sum[f] = _mm512_add_pd(sum[f], _mm512_i32gather_pd(o, table.data() + f, 8));
  }
  const double t2 = thread_seconds();
  double sink = 0.0;
  for (auto& v : sum)
    sink += _mm512_reduce_add_pd(v);
  std::fprintf(stderr, "%s", sink == 12345.678 ? "!" : "");
  std::printf("  %d fields, %8zu records (%7.2f MB): transposed %6.2f ns, gathered %6.2f ns\n", Fields,
              records, 1e-6 * double(table.size() * sizeof(double)), 1e9 * (t1 - t0) / batches,
              1e9 * (t2 - t1) / batches);
}

void records() {
  std::printf(
      "ns per 8 records at random indices (8 masked loads + 8 x 8 transpose, or a gather per field):\n");
  for (std::size_t n : {512, 100'000, 1'000'000})
    compare_records<3>(n);
  for (std::size_t n : {512, 100'000, 1'000'000})
    compare_records<8>(n);
}

}  // namespace

int main() {
  const double cycle = nanoseconds_per_cycle();
  std::printf("clock: %.3f ns per dependent integer add = %.2f GHz\n", cycle, 1.0 / cycle);
  const __m512d one = _mm512_set1_pd(1.0 + 1e-9);
  std::vector<double> table(1 << 16, 1.0);
  const __m256i index = _mm256_setr_epi32(0, 977, 1951, 2927, 3907, 4889, 5869, 6841);
  std::printf("ns (cycles) per 8-wide double instruction, 8 independent chains:\n");
  auto print = [&](const char* name, double ns) { std::printf("  %-11s %6.3f (%5.2f)\n", name, ns, ns / cycle); };
  print("vaddpd", nanoseconds_per_instruction([&](__m512d x) { return _mm512_add_pd(x, one); }));
  print("vmulpd", nanoseconds_per_instruction([&](__m512d x) { return _mm512_mul_pd(x, one); }));
  print("vdivpd", nanoseconds_per_instruction([&](__m512d x) { return _mm512_div_pd(one, x); }));
  print("vsqrtpd", nanoseconds_per_instruction([&](__m512d x) { return _mm512_sqrt_pd(x); }));
  // 8 doubles from 8 cache lines of an L1-resident table (plus the add that keeps the chain).
  print("vgatherdpd", nanoseconds_per_instruction([&](__m512d x) {
          return _mm512_add_pd(x, _mm512_i32gather_pd(index, table.data(), 8));
        }));
  records();
  return 0;
}
