// What libtorch computes with in this process: the BLAS it loaded (found through the library
// that provides sgemm_), that library's threading, libtorch's thread pools, OpenMP and oneDNN.
// `ddp info --system` prints it; the tools warn when the slow reference BLAS is loaded.
#pragma once

#include <string>

namespace ompl_ddp::model {

enum class BlasKind {
  Reference,  ///< Debian's netlib reference BLAS (libblas3): about 10x slower matrix products
  OpenBlas,   ///< OpenBLAS (libopenblas0-openmp, -pthread or -serial)
  Other,      ///< another library provides sgemm_ (MKL, BLIS, ATLAS, ...)
  Unknown,    ///< no sgemm_ in the process (libtorch built without a BLAS)
};

const char* toString(BlasKind kind);

struct ComputeInfo {
  std::string torch_version;     ///< e.g. "1.13.1"
  int torch_threads{0};          ///< intra-op threads (at::get_num_threads)
  int torch_interop_threads{0};  ///< inter-op threads
  bool openmp{false};            ///< libtorch parallelises through OpenMP
  bool mkldnn{false};            ///< oneDNN (MKL-DNN) convolutions available
  bool mkl{false};               ///< libtorch built against Intel MKL
  BlasKind blas{BlasKind::Unknown};
  std::string blas_library;      ///< resolved path of the shared object providing sgemm_ ("" if none)
  std::string blas_config;       ///< openblas_get_config(), "" for other libraries
  std::string blas_threading;    ///< OpenBLAS: "sequential", "pthreads" or "OpenMP"; "" otherwise
  int blas_threads{0};           ///< OpenBLAS: openblas_get_num_threads(); 0 otherwise
};

/// Reads the above from the running process. Cheap (no computation); never throws.
ComputeInfo computeInfo();

/// Sets libtorch's intra-op thread count (OpenMP; an OpenMP OpenBLAS follows it). Throws
/// std::invalid_argument for n < 1.
void setComputeThreads(int n);

/// GFLOP/s of a float32 n x n matrix product through torch::mm on the current thread count:
/// the median of `repeats` timed products after one warm-up. Throws std::invalid_argument for
/// n < 1 or repeats < 1.
double measureMatmulGflops(int n = 1024, int repeats = 5);
/// GFLOP/s of a float32 1-D convolution through torch::conv1d: `batch` signals of `channels`
/// channels and `length` samples, `channels` filters of `kernel` taps, padded to keep the
/// length (the Eq-Net's layer shape); the median of `repeats` after one warm-up. Throws
/// std::invalid_argument for a non-positive size.
double measureConv1dGflops(int batch, int channels, int length, int kernel, int repeats = 5);

/// A one-line warning when the loaded BLAS is the reference one, else "". Names the package
/// to install and the update-alternatives command that selects it.
std::string slowBlasWarning(const ComputeInfo& info);

}  // namespace ompl_ddp::model
