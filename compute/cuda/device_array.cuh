#pragma once
// What the CUDA launch wrappers (compute/**/*_cuda.cu) share: a CUDA error as DeviceError
// (exit 4) naming the call, and a move-only device array freed in its destructor.
#include <cstddef>
#include <string>
#include <vector>

#include <cuda_runtime.h>

#include "engine/util/errors.hpp"

namespace vistf::cuda {

inline void check(cudaError_t status, const char* call) {
    if (status != cudaSuccess) throw DeviceError(std::string("CUDA: ") + call + ": " + cudaGetErrorString(status));
}

template <class T>
class DeviceArray {
public:
    explicit DeviceArray(std::size_t count) : count_(count) {
        if (count_) check(cudaMalloc(reinterpret_cast<void**>(&data_), count_ * sizeof(T)), "cudaMalloc");
    }
    /// A copy of `host` (count elements) on the device.
    DeviceArray(const T* host, std::size_t count) : DeviceArray(count) {
        if (count_) check(cudaMemcpy(data_, host, count_ * sizeof(T), cudaMemcpyHostToDevice), "cudaMemcpy to the device");
    }
    ~DeviceArray() {
        if (data_) cudaFree(data_);
    }
    DeviceArray(const DeviceArray&) = delete;
    DeviceArray& operator=(const DeviceArray&) = delete;
    T* get() const { return data_; }
    void zero() {
        if (count_) check(cudaMemset(data_, 0, count_ * sizeof(T)), "cudaMemset");
    }
    void download(T* host) const {
        if (count_) check(cudaMemcpy(host, data_, count_ * sizeof(T), cudaMemcpyDeviceToHost), "cudaMemcpy to the host");
    }

private:
    std::size_t count_ = 0;
    T* data_ = nullptr;
};

/// After a launch: its configuration error, then (synchronising) any fault while it ran.
inline void check_launch(const char* kernel) {
    check(cudaGetLastError(), kernel);
    check(cudaDeviceSynchronize(), kernel);
}

}  // namespace vistf::cuda
