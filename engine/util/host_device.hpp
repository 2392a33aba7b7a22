#pragma once
// VISTF_HD marks a per-thread kernel body that nvcc builds for the GPU (the CUDA fast path)
// and the host compiler builds for the CPU (its twin tests, tests/cuda): one source, so one
// arithmetic. Such bodies use only what both sides have: plain C math (floorf, ldexpf), no
// std:: algorithms, no exceptions, no allocation.
#ifdef __CUDACC__
#define VISTF_HD __host__ __device__
#else
#define VISTF_HD
#endif
