#include <gtest/gtest.h>

#include <cmath>

#include "ompl_ddp/model/compute.h"

using namespace ompl_ddp::model;

// The set-up installs OpenBLAS and libtorch must load it: on the reference BLAS every matrix
// product, and so training and planning, runs several times slower (docs/SPEED.md).
TEST(Compute, LibtorchLoadsOpenBlasNotTheReferenceBlas) {
  const ComputeInfo info = computeInfo();
  ASSERT_FALSE(info.blas_library.empty()) << "no library in the process provides sgemm_";
  EXPECT_NE(info.blas, BlasKind::Reference) << info.blas_library << ": " << slowBlasWarning(info);
  EXPECT_EQ(info.blas, BlasKind::OpenBlas) << info.blas_library;
  EXPECT_FALSE(info.blas_config.empty());
  EXPECT_EQ(info.blas_threading, "OpenMP") << "the OpenMP build shares libtorch's OpenMP runtime";
  EXPECT_TRUE(slowBlasWarning(info).empty());
}

TEST(Compute, ReportsLibtorchThreadsAndVersion) {
  setComputeThreads(1);
  ComputeInfo info = computeInfo();
  EXPECT_EQ(info.torch_threads, 1);
  EXPECT_FALSE(info.torch_version.empty());
  EXPECT_TRUE(info.openmp);
  EXPECT_THROW(setComputeThreads(0), std::invalid_argument);
}

TEST(Compute, WarningNamesTheLibraryAndTheFix) {
  ComputeInfo info;
  info.blas = BlasKind::Reference;
  info.blas_library = "/usr/lib/x86_64-linux-gnu/blas/libblas.so.3";
  const std::string w = slowBlasWarning(info);
  EXPECT_NE(w.find(info.blas_library), std::string::npos) << w;
  EXPECT_NE(w.find("libopenblas0-openmp"), std::string::npos) << w;
  EXPECT_NE(w.find("update-alternatives"), std::string::npos) << w;
}

TEST(Compute, MatmulTimingIsPositiveAndRefusesBadSizes) {
  const double gflops = measureMatmulGflops(64, 3);
  EXPECT_TRUE(std::isfinite(gflops));
  EXPECT_GT(gflops, 0);
  EXPECT_THROW(measureMatmulGflops(0, 3), std::invalid_argument);
  EXPECT_THROW(measureMatmulGflops(64, 0), std::invalid_argument);
}

TEST(Compute, ConvolutionTimingIsPositiveAndRefusesBadSizes) {
  const double gflops = measureConv1dGflops(2, 16, 33, 5, 3);
  EXPECT_TRUE(std::isfinite(gflops));
  EXPECT_GT(gflops, 0);
  EXPECT_THROW(measureConv1dGflops(0, 16, 33, 5, 3), std::invalid_argument);
  EXPECT_THROW(measureConv1dGflops(2, 16, 33, 0, 3), std::invalid_argument);
  EXPECT_THROW(measureConv1dGflops(2, 16, 33, 5, 0), std::invalid_argument);
}
