// SPDX-License-Identifier: Apache-2.0
// Files written whole or not at all (base/atomic_file, io/image_writer): on a full disk
// every image format fails with a message and leaves the old file and no temporary
// file; SIGTERM while a temporary file is live removes it; output paths that cannot
// be written are refused before any work.
#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "helpers.h"
#include "base/atomic_file.h"
#include "shadecast/base/error.h"
#include "io/image_files.h"

namespace sc = shadecast;
namespace fs = std::filesystem;

namespace {

// A small tmpfs, so the disk is really full (root only: mount(2) needs CAP_SYS_ADMIN).
class SmallDisk {
 public:
  explicit SmallDisk(const testing::TempDir& dir) : path_(dir.file("disk")) {
    fs::create_directories(path_);
    mounted_ = ::mount("tmpfs", path_.c_str(), "tmpfs", 0, "size=64k") == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  size_t entries() const { return size_t(std::distance(fs::directory_iterator(path_), fs::directory_iterator())); }

 private:
  std::string path_;
  bool mounted_ = false;
};

// Noise does not compress: a 256 x 256 frame is about 190 KB as PNG or JPEG, 1 MB as EXR.
sc::Framebuffer noise_frame() {
  sc::Framebuffer fb(256, 256, sc::AovSet{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0, 1);
  for (float& v : fb.rgba) v = u(rng);
  return fb;
}

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("a full disk fails every image format and keeps the old file", "[atomic_file]") {
  testing::TempDir dir;
  SmallDisk disk(dir);
  if (!disk.mounted()) {
    WARN("skipped: mounting a 64 KB tmpfs needs root (the full-disk cases)");
    return;
  }
  const sc::Framebuffer fb = noise_frame();
  for (const char* name : {"frame.png", "frame.jpg", "frame.exr"}) {
    INFO(name);
    const std::string path = disk.file(name);
    std::ofstream(path) << "the old image";
    CHECK_THROWS_WITH(sc::write_frame(path, fb), Catch::Contains(path) && Catch::Contains("No space left"));
    CHECK(contents(path) == "the old image");
    CHECK(disk.entries() == 1);  // no temporary file left
    fs::remove(path);
  }
}

TEST_CASE("SIGTERM while a temporary file is live removes it and still ends the process", "[atomic_file]") {
  testing::TempDir dir;
  const std::string target = dir.file("out.bin");
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGTERM, SIG_DFL);  // as in the program: not Catch's handler, which ours would chain to
    sc::remove_temporary_files_on_signals();
    sc::write_atomically(target, [](const std::string& tmp) {
      std::ofstream(tmp) << "half an image";
      std::raise(SIGTERM);
    });
    ::_exit(0);  // not reached: SIGTERM's default action ends the child
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("output paths that cannot be written are refused before any work", "[atomic_file]") {
  testing::TempDir dir;
  const std::string scene = dir.write("scene.json", "{}");
  CHECK_THROWS_WITH(sc::check_output_path(dir.path().string(), "-o"), Catch::Contains("is a directory"));
  CHECK_THROWS_WITH(sc::check_output_path(scene, "-o", {scene}), Catch::Contains("is the input file"));
  // The same file under another name.
  CHECK_THROWS_WITH(sc::check_output_path(dir.file("./scene.json"), "-o", {scene}), Catch::Contains("is the input file"));
  CHECK_THROWS_WITH(sc::check_output_path(dir.file(std::string(250, 'a') + ".exr"), "-o"),
                    Catch::Contains("name is too long"));
  CHECK_THROWS_WITH(sc::check_output_path(scene + "/x.exr", "-o"), Catch::Contains("is not a folder"));
  if (::geteuid() != 0) {  // root may write anywhere
    fs::create_directories(dir.file("ro"));
    fs::permissions(dir.file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_WITH(sc::check_output_path(dir.file("ro/x.exr"), "-o"), Catch::Contains("cannot write in the folder"));
    fs::permissions(dir.file("ro"), fs::perms::owner_all);
  }
  CHECK_NOTHROW(sc::check_output_path(dir.file("new/folder/x.exr"), "-o", {scene}));
}

TEST_CASE("render killed by SIGTERM or SIGINT while writing its EXR leaves no temporary file", "[atomic_file][cli]") {
  testing::TempDir dir;
  // 2048 x 2048 with 20 channels: about 320 MB, written for a few seconds.
  const std::string scene = dir.write("s.json", R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 2048, "height": 2048},
    "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})");
  fs::create_directories(dir.file("out"));
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    INFO("signal " << sig);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      ::execl(SHADECAST_BIN, SHADECAST_BIN, "render", scene.c_str(), "-o", dir.file("out/a.exr").c_str(), "--aov",
              "z,n,p,terms", "--quiet", static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Wait for the plugin's temporary file, then signal.
    bool seen = false;
    for (int i = 0; i < 600 && !seen; ++i) {
      for (const auto& e : fs::directory_iterator(dir.file("out"))) seen = seen || e.path().filename().string()[0] == '.';
      if (!seen) ::usleep(50000);
    }
    ::kill(child, sig);
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    if (!seen) {
      WARN("skipped: the temporary file was never seen (the write was too quick)");
      continue;
    }
    CHECK(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == sig);
    CHECK(fs::is_empty(dir.file("out")));
  }
}

namespace {

// Runs `body` in a child process and returns its wait status (the parent's Catch
// handlers are replaced there by what each case sets).
template <class F>
int in_child(F body) {
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGHUP, SIG_DFL);
    ::_exit(body());
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  return status;
}

volatile sig_atomic_t host_handler_calls = 0;
void host_handler(int) { host_handler_calls = host_handler_calls + 1; }

}  // namespace

TEST_CASE("a signal the process inherited as ignored stays ignored", "[atomic_file][hostile25]") {
  // nohup, `trap '' INT`, a non-interactive shell's background job: SIGINT ignored. The
  // cleanup handler used to replace that, and SIGINT then ended the process.
  const int status = in_child([] {
    std::signal(SIGINT, SIG_IGN);
    sc::remove_temporary_files_on_signals();
    std::raise(SIGINT);
    return 7;
  });
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 7);
}

TEST_CASE("a host that survives SIGINT keeps the cleanup, and a write under way fails without a file", "[atomic_file][hostile25]") {
  // Python: its handler only notes the signal. With SA_RESETHAND the second Ctrl-C was
  // the default action and ended the interpreter; a write under way renamed a file the
  // handler had unlinked ("cannot rename ... (Success)").
  testing::TempDir dir;
  const std::string target = dir.file("out.bin");
  const int status = in_child([&] {
    std::signal(SIGINT, host_handler);
    sc::remove_temporary_files_on_signals();
    std::raise(SIGINT);
    std::raise(SIGINT);
    if (host_handler_calls != 2) return 1;
    try {
      sc::write_atomically(target, [](const std::string& tmp) {
        std::ofstream(tmp) << "half";
        std::raise(SIGINT);
        std::ofstream(tmp, std::ios::app) << " and the rest";
      });
      return 2;  // must not succeed
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).find("interrupted by a signal") == std::string::npos) return 3;
    }
    try {
      const std::string data(1 << 16, 'x');
      sc::write_atomically(target, [&](const std::string& tmp) {
        sc::CheckedFile file(tmp, target);
        file.write_at(data.data(), 100, 0);
        std::raise(SIGINT);
        file.write_at(data.data(), data.size(), 100);
        file.close_or_throw();
      });
      return 4;
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).find("Interrupted") == std::string::npos) return 5;
    }
    return host_handler_calls == 4 ? 0 : 6;
  });
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("over ulimit -f a write fails with the limit named and leaves no file", "[atomic_file][hostile25]") {
  testing::TempDir dir;
  const std::string target = dir.file("big.bin");
  const int status = in_child([&] {
    struct rlimit r {4096, 4096};
    if (::setrlimit(RLIMIT_FSIZE, &r) != 0) return 10;
    sc::ignore_file_size_signal();
    const std::string data(10000, 'x');
    try {
      sc::write_bytes_atomically(target, data.data(), data.size());
      return 1;
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      return m.find("File too large") != std::string::npos && m.find("ulimit -f) is 4096 bytes") != std::string::npos
                 ? 0 : 2;
    }
  });
  // Before SIGXFSZ was ignored, the signal ended the child (and left the file).
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(fs::is_empty(dir.path()));
}

TEST_CASE("the CLI over ulimit -f says the limit and leaves nothing", "[atomic_file][hostile25][cli]") {
  testing::TempDir dir;
  const std::string scene = dir.write("s.json", R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 256, "height": 256},
    "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})");
  fs::create_directories(dir.file("out"));
  // 64 blocks of 512 bytes: the 256 x 256 float RGBA EXR (1 MB) is over it.
  const testing::RunResult r =
      testing::run_shadecast("render " + scene + " -o " + dir.file("out/a.exr") + " --quiet", dir, "ulimit -f 64;");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("ulimit -f"));
  CHECK(fs::is_empty(dir.file("out")));
}

TEST_CASE("a failed rename keeps its reason", "[atomic_file][hostile25]") {
  testing::TempDir dir;
  // A non-empty folder where the file goes: rename(2) fails (EISDIR); the cleanup of the
  // temporary file used to reset the error, and the message said "(Success)".
  fs::create_directories(dir.file("x.json/inside"));
  CHECK_THROWS_WITH(sc::write_bytes_atomically(dir.file("x.json"), "{}", 2),
                    Catch::Contains("cannot rename") && Catch::Contains("Is a directory"));
}

TEST_CASE("outputs are written through links; a pipe is a stream", "[atomic_file][hostile25]") {
  testing::TempDir dir;
  fs::create_symlink("target.txt", dir.file("link.txt"));  // relative, dangling
  sc::write_bytes_atomically(dir.file("link.txt"), "one", 3);
  CHECK(fs::is_symlink(dir.file("link.txt")));
  CHECK(contents(dir.file("target.txt")) == "one");
  sc::write_bytes_atomically(dir.file("link.txt"), "two", 3);
  CHECK(contents(dir.file("target.txt")) == "two");
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const std::string through = "/proc/self/fd/" + std::to_string(fds[1]);
  sc::write_bytes_atomically(through, "piped", 5);
  char got[8] = {};
  CHECK(::read(fds[0], got, sizeof got) == 5);
  CHECK(std::string(got) == "piped");
  // A stream cannot be sought back: a writer that does is told so.
  CHECK_THROWS_WITH(sc::write_atomically(through,
                                         [&](const std::string& p) {
                                           sc::CheckedFile f(p, through);
                                           f.write_at("ab", 2, 4);
                                           f.close_or_throw();
                                         }),
                    Catch::Contains("seek failed"));
  ::close(fds[0]);
  ::close(fds[1]);
}

TEST_CASE("check_outputs: each output against the inputs and against each other", "[atomic_file][hostile25]") {
  testing::TempDir dir;
  const std::string scene = dir.write("scene.json", "{}");
  fs::create_symlink(dir.file("a.exr"), dir.file("alias.exr"));
  CHECK_NOTHROW(sc::check_outputs({{dir.file("a.exr"), "-o"}, {dir.file("b.json"), "--stats-json"}}, {scene}));
  CHECK_THROWS_WITH(sc::check_outputs({{dir.file("a.exr"), "-o"}, {dir.file("alias.exr"), "--preview"}}, {scene}),
                    Catch::Contains("alias.exr: --preview: is the same file as -o"));
  CHECK_THROWS_WITH(sc::check_outputs({{dir.file("new/../a.exr"), "-o"}, {dir.file("a.exr"), "--json"}}, {}),
                    Catch::Contains("is the same file as -o"));
  CHECK_THROWS_WITH(sc::check_outputs({{dir.file("x.exr"), "-o"}, {scene, "--stats-json"}}, {scene}),
                    Catch::Contains("is the input file"));
  CHECK_NOTHROW(sc::check_outputs({{"/dev/null", "-o"}, {"/dev/null", "--stats-json"}}, {scene}));
}

TEST_CASE("CheckedFile gathers pieces that follow one another into large writes, a seek back at its place",
          "[atomic_file][writes]") {
  testing::TempDir dir;
  const std::string target = dir.file("out.bin");
  // 10 MB in 70-byte pieces (a scanline chunk's size order), then a table written back
  // at offset 8, as OpenEXR's line offset table is.
  const size_t piece = 70, pieces = 150000;
  std::string expected(piece * pieces, '\0');
  for (size_t i = 0; i < expected.size(); ++i) expected[i] = char(i * 7 + i / 977);
  const std::string table(640, 't');
  expected.replace(8, table.size(), table);
  const size_t before = sc::checked_file_system_writes();
  sc::write_atomically(target, [&](const std::string& tmp) {
    sc::CheckedFile file(tmp, target);
    std::string original = expected;
    for (size_t i = 0; i < 8 + table.size(); ++i) original[i] = char(i * 7 + i / 977);
    for (size_t i = 0; i < pieces; ++i) file.write_at(original.data() + i * piece, piece, i * piece);
    file.write_at(table.data(), table.size(), 8);
    file.close_or_throw();
  });
  const size_t writes = sc::checked_file_system_writes() - before;
  // ceil(10.5 MB / 1 MiB) = 11 gathered writes, then the table: 12 (a piece a call was 150,001).
  CHECK(writes == expected.size() / sc::CheckedFile::write_piece + 2);
  std::ifstream in(target, std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(in), {}) == expected);

  // A piece as large as the buffer goes straight through: one call.
  const size_t before_large = sc::checked_file_system_writes();
  sc::write_bytes_atomically(target, expected.data(), expected.size());
  CHECK(sc::checked_file_system_writes() - before_large == 1);

  // Files gathering at once each have a buffer of their own, and a file after them gets
  // one back (the process keeps its buffers): three files' pieces interleaved, twice.
  for (int round = 0; round < 2; ++round) {
    std::vector<std::string> paths, contents;
    std::vector<std::unique_ptr<sc::CheckedFile>> files;
    for (int f = 0; f < 3; ++f) {
      paths.push_back(dir.file("many" + std::to_string(f) + ".bin"));
      contents.push_back(expected.substr(size_t(f) * 1000, 3 * sc::CheckedFile::write_piece / 2 + size_t(f)));
      files.push_back(std::make_unique<sc::CheckedFile>(paths.back(), paths.back()));
    }
    for (size_t at = 0; at < contents[0].size() + 2; at += piece)
      for (size_t f = 0; f < 3; ++f)
        if (at < contents[f].size())
          files[f]->write_at(contents[f].data() + at, std::min(piece, contents[f].size() - at), at);
    for (size_t f = 0; f < 3; ++f) {
      files[f]->close_or_throw();
      std::ifstream back(paths[f], std::ios::binary);
      CHECK(std::string(std::istreambuf_iterator<char>(back), {}) == contents[f]);
    }
  }

  // A stream still refuses a piece out of order, gathered bytes or not.
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const std::string pipe_path = "/proc/self/fd/" + std::to_string(fds[1]);
  sc::CheckedFile stream(pipe_path, "pipe");
  stream.write_at("abcd", 4, 0);
  stream.write_at("ef", 2, 2);
  CHECK_THROWS_WITH(stream.close_or_throw(), Catch::Contains("seek failed"));
  ::close(fds[0]);
  ::close(fds[1]);
}
