// The decoder child (engine/io/child_process.hpp) and the volume it sends back
// (engine/io/volume_wire.hpp): progress crosses from the child on a pipe and reaches the
// caller's Progress on the caller's thread; a cancel or a spinning child ends promptly; the
// child's stderr and memory are bounded; and the parent refuses a result that lies.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <sys/mman.h>
#include <unistd.h>

#include "engine/io/child_process.hpp"
#include "engine/io/gdcm_child.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/io/volume_wire.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace child_test {

using Clock = std::chrono::steady_clock;

io::ChildTask task_named(const std::string& name) {
    return io::ChildTask{.name = name,
                         .budget = 256ull << 20,
                         .library = "the test body",
                         .after_crash = "",
                         .failed = "the test body failed",
                         .work = "testing",
                         .oom_cause = "the test asked too much",
                         .stage = "testing " + name,
                         .setup = {}};
}

const std::function<void(int)> kIgnoreResult = [](int) {};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// True once `pid` is gone and reaped (a zombie still answers kill(pid, 0)).
bool gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

// A Progress that records each report with the thread it came on.
class Recorder : public Progress {
public:
    void report(std::string_view stage, double fraction) const override { got.emplace_back(std::string(stage), fraction, std::this_thread::get_id()); }
    mutable std::vector<std::tuple<std::string, double, std::thread::id>> got;
};

// Cancelled once it has had a report (the child's pid, as the stage), or once `after` has passed.
class Canceller : public Progress {
public:
    explicit Canceller(std::optional<std::chrono::milliseconds> after) : start_(Clock::now()), after_(after) {}
    void report(std::string_view stage, double) const override {
        if (pid == 0) pid = std::stoi(std::string(stage));
        reported = true;
    }
    bool cancelled() const override { return after_ ? Clock::now() - start_ >= *after_ : reported.load(); }
    mutable std::atomic<bool> reported{false};
    mutable pid_t pid = 0;

private:
    Clock::time_point start_;
    std::optional<std::chrono::milliseconds> after_;
};

}  // namespace child_test

using namespace child_test;

TEST(ChildProcess, ReportsReachTheCallersProgressInOrderOnItsThread) {
    // Before: the body called the caller's Progress in the child, so nothing reached it here
    // (and a Progress with a mutex could deadlock the child).
    const std::vector<std::pair<std::string, double>> sent = {{"scanning", 0}, {"scanning", 1}, {"decoding", 0.25}, {"decoding", 0.5},
                                                             {"decoding", 1},  {"sorting", 1}, {std::string(3000, 's'), 0.5}};
    Recorder progress;
    bool received = false;
    io::run_in_child(
        task_named("stages"), progress, {},
        [&](int fd, const Progress& child) {
            for (const auto& [stage, fraction] : sent) child.report(stage, fraction);
            io::write_u64(fd, 42);
        },
        [&](int fd) { received = io::read_u64(fd, "stages") == 42; });
    EXPECT_TRUE(received);
    ASSERT_EQ(progress.got.size(), sent.size());
    for (std::size_t k = 0; k < sent.size(); ++k) {
        const std::string expected = sent[k].first.substr(0, 1024);  // a long stage name is cut
        EXPECT_EQ(std::get<0>(progress.got[k]), expected) << k;
        EXPECT_EQ(std::get<1>(progress.got[k]), sent[k].second) << k;
        EXPECT_EQ(std::get<2>(progress.got[k]), std::this_thread::get_id()) << k;
    }
}

TEST(ChildProcess, ACancelKillsABodyThatReportsForeverAndThrowsAtOnce) {
    Canceller progress(std::nullopt);
    const auto start = Clock::now();
    EXPECT_THROW(io::run_in_child(
                     task_named("forever"), progress, {},
                     [](int, const Progress& child) {
                         // Forever, as far as the test goes: 20 s (before the fix the cancel
                         // never reached the child, and the test failed after these).
                         for (const auto end = Clock::now() + std::chrono::seconds(20); Clock::now() < end;) {
                             child.report(std::to_string(::getpid()), 0.5);
                             ::usleep(1000);
                         }
                     },
                     kIgnoreResult),
                 Cancelled);
    EXPECT_LT(seconds_since(start), 3.0);
    ASSERT_GT(progress.pid, 0);
    EXPECT_TRUE(gone(progress.pid)) << "the child " << progress.pid << " was neither killed nor reaped";
}

TEST(ChildProcess, ACancelKillsABodyThatNeverReports) {
    Canceller progress(std::chrono::milliseconds(300));
    const auto start = Clock::now();
    EXPECT_THROW(io::run_in_child(
                     task_named("silent"), progress, {},
                     [](int, const Progress&) {
                         for (const auto end = Clock::now() + std::chrono::seconds(20); Clock::now() < end;) ::usleep(10000);
                     },
                     kIgnoreResult),
                 Cancelled);
    const double took = seconds_since(start);
    EXPECT_GE(took, 0.3);
    EXPECT_LT(took, 2.0);
}

TEST(ChildProcess, AnExceptionFromTheCallersProgressKillsTheChild) {
    struct Throws : Progress {
        void report(std::string_view stage, double) const override {
            pid = std::stoi(std::string(stage));
            throw std::runtime_error("the caller's progress failed");
        }
        mutable pid_t pid = 0;
    } progress;
    const auto start = Clock::now();
    EXPECT_THROW(io::run_in_child(
                     task_named("throws"), progress, {},
                     [](int, const Progress& child) {
                         child.report(std::to_string(::getpid()), 0);
                         for (const auto end = Clock::now() + std::chrono::seconds(20); Clock::now() < end;) ::usleep(10000);
                     },
                     kIgnoreResult),
                 std::runtime_error);
    EXPECT_LT(seconds_since(start), 3.0);
    ASSERT_GT(progress.pid, 0);
    EXPECT_TRUE(gone(progress.pid));
}

TEST(ChildProcess, AChildThatSpinsIsStoppedByItsCpuLimit) {
    io::ChildTask task = task_named("spin.dcm");
    task.cpu_seconds = 1;
    task.after_crash = "; a file in it is malformed";
    const auto start = Clock::now();
    try {
        io::run_in_child(
            task, Progress::none(), {},
            [](int, const Progress&) {
                // Spins for 30 s of wall time at most (the test then fails instead of hanging).
                volatile std::uint64_t n = 0;
                for (const auto end = Clock::now() + std::chrono::seconds(30); Clock::now() < end;) n = n + 1;
            },
            kIgnoreResult);
        ADD_FAILURE() << "the spinning child was not stopped";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "spin.dcm: the test body used more than 1 s of CPU time and was stopped; a file in it is malformed");
    }
    EXPECT_LT(seconds_since(start), 10.0);
    EXPECT_EQ(io::ChildTask{}.cpu_seconds, 600u);  // the default: ten minutes
}

TEST(ChildProcess, TheLogGetsAtMostItsCapOfTheChildsOutput) {
    std::string log;
    io::run_in_child(
        task_named("chatty"), Progress::none(), [&](std::string_view text) { log = text; },
        [](int, const Progress&) {
            const std::string block(1 << 16, 'x');
            for (int k = 0; k < 48; ++k) io::write_all(STDERR_FILENO, block.data(), block.size());  // 3 MiB
        },
        kIgnoreResult);
    EXPECT_LE(log.size(), io::kMaxChildLogBytes + 200);
    EXPECT_EQ(log.substr(0, 4), "xxxx");
    EXPECT_NE(log.find("[2.0 MiB more of the decoder's output left out]"), std::string::npos) << log.substr(log.size() - std::min<std::size_t>(log.size(), 200));
}

TEST(ChildProcess, ErrorsAndResultsStillComeBack) {
    EXPECT_THROW(io::run_in_child(
                     task_named("bad.dcm"), Progress::none(), {}, [](int, const Progress&) { throw InputError("bad.dcm: broken"); }, kIgnoreResult),
                 InputError);
    try {
        io::run_in_child(
            task_named("f.mnc"), Progress::none(), {}, [](int, const Progress&) { throw InvalidParameter("frame", "3", "0..1"); }, kIgnoreResult);
        ADD_FAILURE();
    } catch (const InvalidParameter& e) {
        EXPECT_EQ(e.name(), "frame");
        EXPECT_EQ(e.range(), "0..1");
    }
    try {
        io::run_in_child(task_named("crash.dcm"), Progress::none(), {}, [](int, const Progress&) { std::raise(SIGABRT); }, kIgnoreResult);
        ADD_FAILURE();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("crashed with signal 6"), std::string::npos) << e.what();
    }
}

TEST(ChildProcess, TheMemoryBudgetIsCappedAtTwiceTheVolumeLimit) {
    const std::size_t saved = io::max_volume_bytes();
    io::set_max_volume_bytes(8u << 20);
    EXPECT_EQ(io::child_memory_budget(0), 16u << 20);
    EXPECT_EQ(io::child_memory_budget(1u << 30), 16u << 20);
    EXPECT_EQ(io::child_memory_budget(std::numeric_limits<std::uint64_t>::max()), 16u << 20);
    io::set_max_volume_bytes(std::size_t{64} << 30);
    EXPECT_EQ(io::child_memory_budget(1u << 20), (64ull << 20) + (256ull << 20));
    EXPECT_EQ(io::child_memory_budget(std::numeric_limits<std::uint64_t>::max()), 128ull << 30);
    // DICOM's budget is the same, of its files' total size.
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "a") << std::string(1000, 'a');
    std::ofstream(dir / "b") << std::string(24, 'b');
    EXPECT_EQ(io::decode_budget({(dir / "a").string(), (dir / "b").string()}), io::child_memory_budget(1024));
    io::set_max_volume_bytes(saved);
}

namespace child_test {

// A MINC 2 file of a 2 x 2 x 2 u8 image whose image-min is 2048 x 4096 doubles never
// written (HDF5 allocates no storage for it: the file stays small), which the reader
// allocates 64 MiB to read.
void write_minc2_with_a_huge_image_min(const std::filesystem::path& path) {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const auto dimorder = [](hid_t obj, const char* order) {
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, std::strlen(order));
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t a = H5Acreate2(obj, "dimorder", type, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(a, type, order);
        H5Aclose(a);
        H5Sclose(space);
        H5Tclose(type);
    };
    const hsize_t image_dims[3] = {2, 2, 2};
    const hid_t image_space = H5Screate_simple(3, image_dims, nullptr);
    const hid_t image = H5Dcreate2(file, "/minc-2.0/image/0/image", H5T_STD_U8LE, image_space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    const unsigned char voxels[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    H5Dwrite(image, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, voxels);
    dimorder(image, "zspace,yspace,xspace");
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_LATE);
    const hsize_t min_dims[2] = {2048, 4096}, max_dims[1] = {1};
    for (const auto& [p, rank, dims, order] : {std::tuple{"/minc-2.0/image/0/image-min", 2, min_dims, "zspace,yspace"},
                                               std::tuple{"/minc-2.0/image/0/image-max", 1, max_dims, "zspace"}}) {
        const hid_t space = H5Screate_simple(rank, dims, nullptr);
        const hid_t ds = H5Dcreate2(file, p, H5T_IEEE_F64LE, space, lcpl, dcpl, H5P_DEFAULT);
        dimorder(ds, order);
        H5Dclose(ds);
        H5Sclose(space);
    }
    H5Pclose(dcpl);
    H5Dclose(image);
    H5Sclose(image_space);
    H5Pclose(lcpl);
    H5Fclose(file);
}

}  // namespace child_test

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(Minc, TheHdf5ChildMayNotTakeMoreThanTwiceTheVolumeLimit) {
    const auto path = test::scratch_dir() / "huge_image_min.mnc";
    write_minc2_with_a_huge_image_min(path);
    ASSERT_LT(std::filesystem::file_size(path), 64u << 10);
    const auto error_of = [&] {
        try {
            io::read_volume(path);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    // Under the machine's volume limit the 64 MiB fit (whatever the reader then makes of them).
    EXPECT_EQ(error_of().find("needs more than"), std::string::npos) << error_of();
    // Under a 16 MiB limit the child may take 32 MiB. Before the fix it had 2 x 16 MiB +
    // 64 x the file + 256 MiB, and read the 64 MiB.
    const std::size_t saved = io::max_volume_bytes();
    io::set_max_volume_bytes(16u << 20);
    const std::string e = error_of();
    io::set_max_volume_bytes(saved);
    // Depends on the build: under AddressSanitizer an allocation past the child's limit aborts
    // it (ASan's operator new does not throw), and the file is refused as malformed instead.
    if (kAddressSanitizer) EXPECT_NE(e.find(path.filename().string() + ": the HDF5 library failed on this MINC 2 file"), std::string::npos) << e;
    else EXPECT_NE(e.find(path.filename().string() + ": reading needs more than 32.0 MiB of memory; the HDF5 file is probably malformed"), std::string::npos) << e;
}

namespace child_test {

// The wire written by hand, field by field (volume_wire.cpp's format), so that each can lie.
struct Wire {
    std::string magic = "VISTFVOL";
    std::uint64_t version = 1;
    std::array<std::uint64_t, 3> dims{2, 3, 4};
    std::array<double, 3> spacing{0.5, 1, 2.5};
    std::uint64_t type = 2;  // u16
    std::uint64_t has_axes = 1;
    std::array<double, 9> axes{1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::uint64_t has_origin = 1;
    std::array<double, 3> origin{-10, 20, 30.5};
    std::int64_t frame = 1, frames = 3;
    std::string modality = "CT", format = "dicom";
    std::vector<std::string> warnings{"lies.dcm: first", "lies.dcm: second"};
    std::optional<std::uint64_t> warning_count, first_warning_length, modality_length;
    std::uint64_t data_bytes = 48;
    std::string data = std::string(48, '\x07');
    std::string after;
};

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
void put_u64(std::string& out, std::uint64_t v) { put(out, &v, sizeof v); }

std::string encode(const Wire& w) {
    std::string out = w.magic;
    put_u64(out, w.version);
    for (std::uint64_t d : w.dims) put_u64(out, d);
    put(out, w.spacing.data(), sizeof w.spacing);
    put_u64(out, w.type);
    put_u64(out, w.has_axes);
    if (w.has_axes == 1) put(out, w.axes.data(), sizeof w.axes);
    put_u64(out, w.has_origin);
    if (w.has_origin == 1) put(out, w.origin.data(), sizeof w.origin);
    put_u64(out, static_cast<std::uint64_t>(w.frame));
    put_u64(out, static_cast<std::uint64_t>(w.frames));
    put_u64(out, w.modality_length.value_or(w.modality.size()));
    out += w.modality;
    put_u64(out, w.format.size());
    out += w.format;
    put_u64(out, w.warning_count.value_or(w.warnings.size()));
    for (std::size_t k = 0; k < w.warnings.size(); ++k) {
        put_u64(out, k == 0 && w.first_warning_length ? *w.first_warning_length : w.warnings[k].size());
        out += w.warnings[k];
    }
    put_u64(out, w.data_bytes);
    out += w.data;
    out += w.after;
    return out;
}

// A memfd holding `bytes`, read from its start.
struct MemFd {
    explicit MemFd(const std::string& bytes) : fd(::memfd_create("wire-test", MFD_CLOEXEC)) {
        io::write_all(fd, bytes.data(), bytes.size());
        ::lseek(fd, 0, SEEK_SET);
    }
    MemFd(const MemFd&) = delete;
    MemFd& operator=(const MemFd&) = delete;
    ~MemFd() { ::close(fd); }
    int fd;
};

Volume receive(const std::string& bytes, std::int64_t frame = 1) {
    const MemFd m(bytes);
    return io::receive_volume(m.fd, "lies.dcm", frame);
}

Volume honest_volume() {
    Volume v;
    v.dims = {2, 3, 4};
    v.spacing = {0.5, 1, 2.5};
    v.type = ScalarType::u16;
    v.patient_axes = std::array<std::array<double, 3>, 3>{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    v.origin = std::array<double, 3>{-10, 20, 30.5};
    v.frame = 1;
    v.frames = 3;
    v.modality = "CT";
    v.format = "dicom";
    v.warnings = {"lies.dcm: first", "lies.dcm: second"};
    v.data.assign(48, std::byte{7});
    v.source = "not sent";
    return v;
}

}  // namespace child_test

TEST(ChildVolumeWire, SendAndReceiveKeepEveryField) {
    const Volume v = honest_volume();
    const MemFd m("");
    io::send_volume(m.fd, v);
    ::lseek(m.fd, 0, SEEK_SET);
    const Volume r = io::receive_volume(m.fd, "lies.dcm", 1);
    EXPECT_EQ(r.dims, v.dims);
    EXPECT_EQ(r.spacing, v.spacing);
    EXPECT_EQ(r.type, v.type);
    EXPECT_EQ(r.patient_axes, v.patient_axes);
    EXPECT_EQ(r.origin, v.origin);
    EXPECT_EQ(r.frame, 1);
    EXPECT_EQ(r.frames, 3);
    EXPECT_EQ(r.modality, "CT");
    EXPECT_EQ(r.format, "dicom");
    EXPECT_EQ(r.warnings, v.warnings);
    EXPECT_EQ(r.data, v.data);
    EXPECT_EQ(r.source, "lies.dcm");
    // Without axes and origin, and with more warnings than cross: the last says so.
    Volume plain = honest_volume();
    plain.patient_axes.reset();
    plain.origin.reset();
    plain.warnings.assign(io::kMaxWireWarnings + 5, std::string(io::kMaxWireWarningBytes + 10, 'w'));
    plain.source = "many.mnc";
    const MemFd n("");
    io::send_volume(n.fd, plain);
    ::lseek(n.fd, 0, SEEK_SET);
    const Volume p = io::receive_volume(n.fd, "many.mnc", 1);
    EXPECT_FALSE(p.patient_axes);
    EXPECT_FALSE(p.origin);
    ASSERT_EQ(p.warnings.size(), io::kMaxWireWarnings);
    EXPECT_EQ(p.warnings.front().size(), io::kMaxWireWarningBytes);
    EXPECT_EQ(p.warnings.back(), "many.mnc: 6 more warnings left out");
}

TEST(ChildVolumeWire, TheHandWrittenWireIsWhatSendVolumeWrites) {
    const MemFd m("");
    io::send_volume(m.fd, honest_volume());
    std::string sent(static_cast<std::size_t>(::lseek(m.fd, 0, SEEK_CUR)), '\0');
    ASSERT_EQ(::pread(m.fd, sent.data(), sent.size(), 0), static_cast<ssize_t>(sent.size()));
    EXPECT_EQ(sent, encode(Wire{}));
    EXPECT_NO_THROW(receive(encode(Wire{})));
}

TEST(ChildVolumeWire, EachLieIsRefusedNamingTheFile) {
    const std::uint64_t huge = std::uint64_t{1} << 40;
    struct Lie {
        const char* what;
        std::function<void(Wire&)> tell;
        std::string says;
        std::int64_t frame = 1;
    };
    const std::vector<Lie> lies = {
        {"not a volume", [](Wire& w) { w.magic = "VISTFVOX"; }, "does not start as a volume"},
        {"another version", [](Wire& w) { w.version = 2; }, "has version 2, not 1"},
        {"type past the enum", [](Wire& w) { w.type = 8; }, "has an unknown scalar type 8"},
        {"type far past the enum", [](Wire& w) { w.type = std::uint64_t{1} << 32; }, "has an unknown scalar type 4294967296"},
        {"a zero dimension", [](Wire& w) { w.dims = {2, 0, 4}; w.data_bytes = 0; w.data.clear(); }, ": invalid dimensions 2 x 0 x 4"},
        {"dims whose product wraps", [=](Wire& w) { w.dims = {huge, huge, huge}; w.data_bytes = 0; w.data.clear(); }, "of memory available"},
        {"dims whose bytes wrap size_t", [](Wire& w) { w.dims = {std::uint64_t{1} << 32, std::uint64_t{1} << 31, 1}; w.data_bytes = 0; }, "of memory available"},
        {"a dimension past int64", [](Wire& w) { w.dims = {std::uint64_t{1} << 63, 1, 1}; }, "has dimension 9223372036854775808 along axis 0"},
        {"too few data bytes", [](Wire& w) { w.data_bytes = 47; w.data.resize(47); }, "holds 47 bytes of voxels, not the 48 its 2 x 3 x 4 u16 voxels take"},
        {"too many data bytes", [](Wire& w) { w.data_bytes = 96; w.data.resize(96); }, "holds 96 bytes of voxels, not the 48"},
        {"an absurd data size", [](Wire& w) { w.data_bytes = std::numeric_limits<std::uint64_t>::max(); }, "holds 18446744073709551615 bytes of voxels, not the 48"},
        {"data cut short", [](Wire& w) { w.data.resize(10); }, "is cut short"},
        {"bytes after the data", [](Wire& w) { w.after = "x"; }, "goes on after its voxels"},
        {"no frames", [](Wire& w) { w.frames = 0; w.frame = 0; }, "is frame 0 of 0"},
        {"a negative frame", [](Wire& w) { w.frame = -1; }, "is frame -1 of 3"},
        {"a frame past the frames", [](Wire& w) { w.frame = 3; }, "is frame 3 of 3"},
        {"another frame than asked", [](Wire& w) { w.frame = 2; }, "is frame 2, not the frame 1 asked for"},
        {"NaN spacing", [](Wire& w) { w.spacing[1] = std::nan(""); }, "has spacing nan along axis 1"},
        {"zero spacing", [](Wire& w) { w.spacing[0] = 0; }, "has spacing 0.000000 along axis 0"},
        {"negative spacing", [](Wire& w) { w.spacing[2] = -1; }, "has spacing -1.000000 along axis 2"},
        {"infinite spacing", [](Wire& w) { w.spacing[2] = HUGE_VAL; }, "has spacing inf along axis 2"},
        {"an axes flag of 2", [](Wire& w) { w.has_axes = 2; }, "has a patient axes flag 2, neither 0 nor 1"},
        {"NaN patient axes", [](Wire& w) { w.axes[4] = std::nan(""); }, "has a non-finite patient axis"},
        {"an origin without axes", [](Wire& w) { w.has_axes = 0; }, "has an origin without patient axes"},
        {"an infinite origin", [](Wire& w) { w.origin[0] = -HUGE_VAL; }, "has a non-finite origin"},
        {"an absurd modality", [=](Wire& w) { w.modality_length = huge; }, "has a modality of 1099511627776 bytes (at most 256)"},
        {"a long format name", [](Wire& w) { w.format = std::string(257, 'f'); }, "has a format name of 257 bytes (at most 256)"},
        {"a billion warnings", [](Wire& w) { w.warning_count = 1000000000; }, "has 1000000000 warnings (at most 1000)"},
        {"a gigabyte warning", [](Wire& w) { w.first_warning_length = 1u << 30; }, "has a warning of 1073741824 bytes (at most 16384)"},
        {"more warnings than sent", [](Wire& w) { w.warning_count = 3; }, "is cut short"},  // the data size read as a third warning's length
    };
    for (const Lie& lie : lies) {
        Wire w;
        lie.tell(w);
        try {
            receive(encode(w), lie.frame);
            ADD_FAILURE() << lie.what << ": accepted";
        } catch (const InputError& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.rfind("lies.dcm: the decoder's result", 0), 0u) << lie.what << ": " << m;
            EXPECT_NE(m.find(lie.says), std::string::npos) << lie.what << ": " << m;
        }
    }
    // Cut anywhere, the wire is refused, never read past.
    const std::string whole = encode(Wire{});
    for (std::size_t n = 0; n < whole.size(); ++n) EXPECT_THROW(receive(whole.substr(0, n)), InputError) << n << " of " << whole.size() << " bytes";
}
