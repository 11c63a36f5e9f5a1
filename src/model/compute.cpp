#include "ompl_ddp/model/compute.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <ATen/Parallel.h>
#include <ATen/Version.h>
#include <torch/torch.h>

namespace ompl_ddp::model {

namespace {

template <typename Fn>
Fn lookup(const char* name) {
  return reinterpret_cast<Fn>(::dlsym(RTLD_DEFAULT, name));
}

// Debian installs each BLAS in its own folder and points libblas.so.3 at one of them through
// update-alternatives: .../blas/libblas.so.3 is the reference, .../openblas-*/ OpenBLAS. Only
// the library that provides sgemm_ counts: Debian's LAPACK alternative may load OpenBLAS's
// libopenblas.so.0 (and its openblas_* functions) beside the reference BLAS.
BlasKind classify(const std::string& path) {
  const std::filesystem::path p(path);
  if (path.find("openblas") != std::string::npos) return BlasKind::OpenBlas;
  if (p.parent_path().filename() == "blas" || p.filename().string().rfind("libblas.so", 0) == 0) return BlasKind::Reference;
  return BlasKind::Other;
}

}  // namespace

const char* toString(BlasKind kind) {
  switch (kind) {
    case BlasKind::Reference: return "reference BLAS";
    case BlasKind::OpenBlas: return "OpenBLAS";
    case BlasKind::Other: return "other BLAS";
    case BlasKind::Unknown: break;
  }
  return "no BLAS";
}

ComputeInfo computeInfo() {
  ComputeInfo info;
  info.torch_version = TORCH_VERSION;
  info.torch_threads = at::get_num_threads();
  info.torch_interop_threads = at::get_num_interop_threads();
  info.openmp = at::hasOpenMP();
  info.mkldnn = at::hasMKLDNN();
  info.mkl = at::hasMKL();

  void* sgemm = ::dlsym(RTLD_DEFAULT, "sgemm_");
  Dl_info where{};
  if (sgemm != nullptr && ::dladdr(sgemm, &where) != 0 && where.dli_fname != nullptr) {
    std::error_code ec;
    const auto resolved = std::filesystem::canonical(where.dli_fname, ec);
    info.blas_library = ec ? std::string(where.dli_fname) : resolved.string();
  }
  if (info.blas_library.empty()) return info;
  info.blas = classify(info.blas_library);
  if (info.blas != BlasKind::OpenBlas) return info;
  const auto get_config = lookup<char* (*)()>("openblas_get_config");
  const auto get_parallel = lookup<int (*)()>("openblas_get_parallel");
  const auto get_threads = lookup<int (*)()>("openblas_get_num_threads");
  if (get_config != nullptr) info.blas_config = get_config();
  if (get_parallel != nullptr) {
    const int mode = get_parallel();
    info.blas_threading = mode == 0 ? "sequential" : mode == 1 ? "pthreads" : mode == 2 ? "OpenMP" : "unknown";
  }
  if (get_threads != nullptr) info.blas_threads = get_threads();
  return info;
}

void setComputeThreads(int n) {
  if (n < 1) throw std::invalid_argument("thread count must be >= 1, got " + std::to_string(n));
  torch::set_num_threads(n);
}

namespace {

// The median of `repeats` timed calls of f after one warm-up (thread pools, page faults).
template <class F>
double medianSeconds(int repeats, const F& f) {
  if (repeats < 1) throw std::invalid_argument("repeats must be >= 1, got " + std::to_string(repeats));
  f();
  std::vector<double> seconds;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(seconds.begin(), seconds.begin() + repeats / 2, seconds.end());
  return std::max(seconds[static_cast<std::size_t>(repeats / 2)], 1e-12);
}

}  // namespace

double measureMatmulGflops(int n, int repeats) {
  if (n < 1) throw std::invalid_argument("matrix size must be >= 1, got " + std::to_string(n));
  torch::InferenceMode inference;
  const torch::Tensor a = torch::rand({n, n});
  const torch::Tensor b = torch::rand({n, n});
  torch::Tensor c;
  const double median = medianSeconds(repeats, [&] { c = torch::mm(a, b); });
  return 2.0 * n * static_cast<double>(n) * n / median * 1e-9;
}

double measureConv1dGflops(int batch, int channels, int length, int kernel, int repeats) {
  if (batch < 1 || channels < 1 || length < 1 || kernel < 1) {
    throw std::invalid_argument("convolution sizes must be >= 1, got batch " + std::to_string(batch) + ", channels " +
                                std::to_string(channels) + ", length " + std::to_string(length) + ", kernel " + std::to_string(kernel));
  }
  torch::InferenceMode inference;
  const torch::Tensor x = torch::rand({batch, channels, length});
  const torch::Tensor w = torch::rand({channels, channels, kernel});
  torch::Tensor y;
  const double median = medianSeconds(repeats, [&] { y = torch::conv1d(x, w, {}, 1, kernel / 2); });
  return 2.0 * batch * static_cast<double>(channels) * channels * kernel * length / median * 1e-9;
}

std::string slowBlasWarning(const ComputeInfo& info) {
  if (info.blas != BlasKind::Reference) return "";
  return "libtorch runs on the reference BLAS (" + info.blas_library +
         "): matrix products are about 10x slower than with OpenBLAS. Install it with "
         "'apt-get install libopenblas0-openmp' (scripts/setup.sh does) or select it with "
         "'update-alternatives --config libblas.so.3-x86_64-linux-gnu'";
}

}  // namespace ompl_ddp::model
