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
#include "shadecast/io/image_io.h"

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
    CHECK_THROWS_WITH(sc::write_image(path, fb), Catch::Contains(path) && Catch::Contains("No space left"));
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
