// Files written whole or not at all (base/atomic_file, io/image_writer): on a full disk
// every image format fails with a message and leaves the old file and no temporary
// file; SIGTERM while a temporary file is live removes it; output paths that cannot
// be written are refused before any work.
#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>

#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include "helpers.h"
#include "shadecast/base/atomic_file.h"
#include "shadecast/base/error.h"
#include "shadecast/io/image_files.h"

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
  for (int sig : {SIGTERM, SIGINT}) {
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
