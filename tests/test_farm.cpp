// SPDX-License-Identifier: Apache-2.0
// What a render farm relies on (docs/output.md, "Splitting one image or an animation
// over machines"): --frames renders exactly the frames it names, every EXR records its
// provenance (hashes checked against coreutils' sha256sum, not the code under test),
// --skip-existing keeps only what was made alike, and `shadecast assemble` gives the
// whole frame's bits or refuses by name. The real engines (Slurm, GNU parallel) are
// driven by tests/farm/*.sh.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include <OpenImageIO/imageio.h>

#include "helpers.h"
#include "base/content_hash.h"
#include "base/cpu_target.h"
#include "io/band_assembly.h"
#include "io/exr_file.h"
#include "io/png_file.h"
#include "io/provenance.h"
#include "shadecast/base/error.h"
#include "trace/accel.h"

using namespace shadecast;
using Catch::Matchers::Contains;

namespace {

const char* scene_text = R"({
  "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 32, "height": 24},
  "ambient": [0.1, 0.1, 0.1],
  "objects": [{"mesh": "quad.obj"}, {"sphere": {"center": [0.6, 0.3, 0.2], "radius": 0.4}}],
  "lights": [{"type": "point", "name": "key", "position": [2, 2, 4], "color": [1, 1, 1]}]
})";
const char* quad_obj = "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl red\nf 1 2 3 4\n";
const char* quad_mtl = "newmtl red\nKa 0.2 0 0\nKd 0.8 0.1 0.1\nKs 0.5 0.5 0.5\nNs 20\n";
const char* cams_text = R"([
  {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12},
  {"position": [1, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12},
  {"position": [2, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12},
  {"position": [2, 1, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12},
  {"position": [1, 1, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12},
  {"position": [0, 1, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12}])";

struct Farm {
  testing::TempDir dir;
  std::string scene, cams;
  Farm() {
    dir.write("quad.obj", quad_obj);
    dir.write("quad.mtl", quad_mtl);
    scene = dir.write("s.json", scene_text);
    cams = dir.write("cams.json", cams_text);
  }
  testing::RunResult run(const std::string& args) const { return testing::run_shadecast(args, dir); }
};

// coreutils' SHA-256 of a file: an implementation the code under test does not share.
std::string sha256sum(const std::string& path) {
  std::FILE* p = ::popen(("sha256sum '" + path + "'").c_str(), "r");
  REQUIRE(p);
  char hex[65] = {};
  const size_t n = std::fread(hex, 1, 64, p);
  ::pclose(p);
  REQUIRE(n == 64);
  return hex;
}

// An EXR as OpenImageIO reads it: every channel's 32-bit words in the file's own
// formats (a float's bits, the id's integer), the windows and the string attributes.
struct ExrBits {
  int x = 0, y = 0, width = 0, height = 0, full_width = 0, full_height = 0;
  std::vector<std::string> channels;
  std::vector<std::string> formats;
  std::vector<uint32_t> words;
  std::map<std::string, std::string> attributes;  // shadecast:...
};

ExrBits read_bits(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  const OIIO::ImageSpec& spec = in->spec();
  ExrBits b;
  b.x = spec.x, b.y = spec.y, b.width = spec.width, b.height = spec.height;
  b.full_width = spec.full_width, b.full_height = spec.full_height;
  for (int c = 0; c < spec.nchannels; ++c) {
    b.channels.push_back(spec.channelnames[size_t(c)]);
    b.formats.push_back(spec.channelformat(c).c_str());
    REQUIRE(spec.channelformat(c).size() == 4);
  }
  b.words.resize(size_t(spec.width) * spec.height * spec.nchannels);
  REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, b.words.data()));
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.name().string().rfind("shadecast:", 0) == 0) b.attributes[p.name().string()] = p.get_string();
  return b;
}

std::string attribute(const std::string& path, const std::string& name) {
  const ExrBits b = read_bits(path);
  const auto it = b.attributes.find(name);
  return it == b.attributes.end() ? "(none)" : it->second;
}

ino_t inode(const std::string& path) {
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  return st.st_ino;
}

}  // namespace

TEST_CASE("sha256_of_file gives FIPS 180-2's test vectors", "[farm][provenance]") {
  testing::TempDir dir;
  CHECK(sha256_of_file(dir.write("abc", "abc")) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_of_file(dir.write("empty", "")) == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // Past one read buffer (1 MiB): against coreutils.
  const std::string big = dir.write("big", std::string(3 << 20, 'x') + "tail");
  CHECK(sha256_of_file(big) == sha256sum(big));
  CHECK_THROWS_WITH(sha256_of_file(dir.file("nothere")), Contains("nothere: cannot read"));
}

// The render job hashes its inputs on a thread of its own while the frames render
// (io/provenance.h, hash_inputs_later): the same digests as coreutils', whichever thread
// makes them, and a file that cannot be read is said by name when they are asked for.
TEST_CASE("the inputs' hashes made on their own thread are the files' SHA-256, or an error naming the file",
          "[farm][provenance]") {
  testing::TempDir dir;
  InputFiles files;
  files.scene = dir.write("s.json", "{}");
  files.meshes = {dir.write("a.obj", "v 0 0 0\n"), dir.write("b.obj", std::string(3 << 20, 'v') + "\n")};
  files.materials = {dir.write("a.mtl", "newmtl m\n")};
  files.missing_maps = {"maps/gone.png"};
  files.cameras = dir.write("cams.json", "[]");
  for (int threads : {0, 1, 2}) {
    INFO("threads " << threads);
    const InputHashes h = hash_inputs_later(files, threads).get();
    CHECK(h.scene == sha256sum(files.scene));
    CHECK(h.meshes == std::vector<std::string>{sha256sum(files.meshes[0]), sha256sum(files.meshes[1])});
    CHECK(h.materials == std::vector<std::string>{sha256sum(files.materials[0])});
    CHECK(h.missing_maps == files.missing_maps);
    CHECK(h.cameras == sha256sum(files.cameras));
  }
  files.meshes.push_back(dir.file("gone.obj"));
  for (int threads : {0, 1}) {
    INFO("threads " << threads);
    const PendingHashes pending = hash_inputs_later(files, threads);
    CHECK_THROWS_WITH(pending.get(), Contains("gone.obj: cannot read"));
    CHECK_THROWS_AS(pending.get(), InputError);  // asked again: the same error, not a broken future
  }
}

TEST_CASE("render --frames renders exactly frames A, A+S, ... <= B, each as --frame N does", "[farm][frames]") {
  Farm f;
  const auto r = f.run("render " + f.scene + " --cameras " + f.cams + " --frames 1:5:2 -o " + f.dir.file("a/f_#.exr") +
                       " --aov id,z --quiet");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (int k = 0; k < 6; ++k)
    CHECK(std::filesystem::exists(f.dir.file("a/f_" + std::to_string(k) + ".exr")) == (k == 1 || k == 3 || k == 5));
  // Frame 4 alone: the range A:B with the step 1 and with A = B.
  REQUIRE(f.run("render " + f.scene + " --cameras " + f.cams + " --frames 4:4 -o " + f.dir.file("b/f_#.exr") + " --quiet")
              .exit_code == 0);
  CHECK(std::filesystem::exists(f.dir.file("b/f_4.exr")));
  CHECK(std::distance(std::filesystem::directory_iterator(f.dir.file("b")), {}) == 1);
  for (int k : {1, 3, 5}) {
    const std::string one = f.dir.file("c/f_" + std::to_string(k) + ".exr");
    REQUIRE(f.run("render " + f.scene + " --cameras " + f.cams + " --frame " + std::to_string(k) + " -o " +
                  f.dir.file("c/f_#.exr") + " --aov id,z --quiet")
                .exit_code == 0);
    const ExrBits a = read_bits(f.dir.file("a/f_" + std::to_string(k) + ".exr")), c = read_bits(one);
    CHECK(a.words == c.words);
    CHECK(a.attributes.at("shadecast:frame") == std::to_string(k));
    // Three frames in one process: the SAH build; one frame: the fast one.
    CHECK(a.attributes.at("shadecast:bvh") == "quality");
    CHECK(c.attributes.at("shadecast:bvh") == "fast");
  }
}

// --bvh auto: the SAH build only when the job's primary rays pay its extra build time
// back (100 rays a primitive, bench/RESULTS.md), whatever the number of frames.
TEST_CASE("render --bvh auto weighs the rays of the frames against the primitives", "[farm][frames][bvh]") {
  CHECK(cheapest_build(99, 1) == BuildQuality::fast);
  CHECK(cheapest_build(100, 1) == BuildQuality::quality);
  // 1M triangles at 1080p (2,073,600 rays a frame): 48 frames pay it back, 47 do not.
  CHECK(cheapest_build(47 * 2073600.0, 1e6) == BuildQuality::fast);
  CHECK(cheapest_build(49 * 2073600.0, 1e6) == BuildQuality::quality);

  // The quad and the sphere are 3 primitives; one 16x12 frame is 192 rays (fast), the same
  // frame supersampled 2x2 is 768 (quality); the farm test above has 3 frames (quality).
  Farm f;
  const auto bvh_of = [&](const std::string& args) {
    const auto r = f.run("render " + f.scene + " --cameras " + f.cams + " " + args + " -o " + f.dir.file("bvh_#.exr") +
                         " --quiet");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return read_bits(f.dir.file("bvh_0.exr")).attributes.at("shadecast:bvh");
  };
  CHECK(bvh_of("--frame 0") == "fast");
  CHECK(bvh_of("--frame 0 --supersample 2") == "quality");
  CHECK(bvh_of("--frame 0 --supersample 2 --bvh fast") == "fast");
  CHECK(bvh_of("--frame 0 --bvh quality") == "quality");
}

TEST_CASE("render --frames is checked strictly: one message, exit 1, nothing written", "[farm][frames][errors]") {
  Farm f;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--frames 4:2", "--frames 4:2: the first frame is after the last"},
      {"--frames 0:5:0", "--frames 0:5:0: the step must be at least 1"},
      {"--frames 0:6", "--frames 0:6: " + f.cams + " holds 6 cameras (frames 0 to 5)"},
      {"--frames 2", "--frames 2: expected A:B or A:B:S"},
      {"--frames 1:2:3:4", "expected A:B or A:B:S"},
      {"--frames -1:2", "expected A:B or A:B:S"},
      {"--frames 1:x", "expected A:B or A:B:S"},
      {"--frames 1:2:", "expected A:B or A:B:S"},
      {"--frames 1:99999999999", "expected A:B or A:B:S"},
  };
  for (const auto& [args, expect] : cases) {
    const auto r = f.run("render " + f.scene + " --cameras " + f.cams + " " + args + " -o " + f.dir.file("e/f_#.exr"));
    INFO(args << ": " << r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(expect));
    CHECK_FALSE(std::filesystem::exists(f.dir.file("e")));
  }
  const auto no_cams = f.run("render " + f.scene + " --frames 0:1 -o " + f.dir.file("e/f_#.exr"));
  CHECK(no_cams.exit_code == 1);
  CHECK_THAT(no_cams.output, Contains("--frames: needs --cameras"));
  const auto both = f.run("render " + f.scene + " --cameras " + f.cams + " --frames 0:1 --frame 1 -o " + f.dir.file("e/f_#.exr"));
  CHECK(both.exit_code != 0);
  CHECK_THAT(both.output, Contains("--frame excludes --frames"));
  const auto png = f.run("render " + f.scene + " -o " + f.dir.file("e.png") + " --skip-existing");
  CHECK(png.exit_code == 1);
  CHECK_THAT(png.output, Contains("--skip-existing needs an EXR"));
}

TEST_CASE("every EXR records its provenance: content hashes, settings, tile and frame", "[farm][provenance]") {
  Farm f;
  const auto r = f.run("render " + f.scene + " --cameras " + f.cams + " --frame 2 --tile 1/3 --shading gouraud -o " +
                       f.dir.file("f_#.exr") + " --quiet");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const ExrBits b = read_bits(f.dir.file("f_2.exr"));
  const auto version = f.run("--version");
  CHECK_THAT(version.output, Contains("shadecast " + b.attributes.at("shadecast:version")));
  CHECK(b.attributes.at("shadecast:scene_sha256") == sha256sum(f.scene));
  CHECK(b.attributes.at("shadecast:meshes_sha256") == sha256sum(f.dir.file("quad.obj")));
  CHECK(b.attributes.at("shadecast:materials_sha256") == sha256sum(f.dir.file("quad.mtl")));
  CHECK(b.attributes.at("shadecast:cameras_sha256") == sha256sum(f.cams));
  CHECK(b.attributes.at("shadecast:frame") == "2");
  CHECK(b.attributes.at("shadecast:tile") == "1/3");
  CHECK(b.attributes.at("shadecast:bvh") == "fast");
  const std::string& s = b.attributes.at("shadecast:settings");
  for (const char* item : {"camera.position=[2,0,4]", "camera.width=16", "camera.height=12", "shading=gouraud",
                           "specular_model=phong", "supersample=1", "aov=none", "two_sided=true"})
    CHECK_THAT(s, Contains(item));
  CHECK_THAT(s, !Contains("threads"));  // the bits do not depend on it

  // Content, not paths: the same files elsewhere give the same provenance.
  testing::TempDir elsewhere;
  for (const char* name : {"quad.obj", "quad.mtl", "s.json", "cams.json"})
    std::filesystem::copy_file(f.dir.file(name), elsewhere.file(name));
  REQUIRE(testing::run_shadecast("render " + elsewhere.file("s.json") + " --cameras " + elsewhere.file("cams.json") +
                                     " --frame 2 --tile 1/3 --shading gouraud -o " + elsewhere.file("f_#.exr") + " --quiet",
                                 elsewhere)
              .exit_code == 0);
  CHECK(read_bits(elsewhere.file("f_2.exr")).attributes == b.attributes);
  // A changed MTL is a changed input.
  elsewhere.write("quad.mtl", std::string(quad_mtl) + "# edited\n");
  REQUIRE(testing::run_shadecast("render " + elsewhere.file("s.json") + " -o " + elsewhere.file("g.exr") + " --quiet",
                                 elsewhere)
              .exit_code == 0);
  CHECK(attribute(elsewhere.file("g.exr"), "shadecast:materials_sha256") == sha256sum(elsewhere.file("quad.mtl")));
  CHECK(attribute(elsewhere.file("g.exr"), "shadecast:materials_sha256") != b.attributes.at("shadecast:materials_sha256"));
  // No sequence, no tile: neither is recorded.
  CHECK(attribute(elsewhere.file("g.exr"), "shadecast:frame") == "(none)");
  CHECK(attribute(elsewhere.file("g.exr"), "shadecast:tile") == "(none)");
}

TEST_CASE("render --skip-existing renders only what is missing or was made otherwise", "[farm][skip]") {
  Farm f;
  const std::string out = f.dir.file("seq/f_#.exr");
  const std::string render = "render " + f.scene + " --cameras " + f.cams + " -o " + out;
  REQUIRE(f.run(render + " --frames 0:3 --quiet").exit_code == 0);
  const auto frame = [&](int k) { return f.dir.file("seq/f_" + std::to_string(k) + ".exr"); };
  std::filesystem::remove(frame(2));
  const ino_t kept[] = {inode(frame(0)), inode(frame(1)), inode(frame(3))};

  // Frames 0 to 5: 2, 4 and 5 are missing; one frame rendered would take the fast build,
  // three take the SAH one.
  const auto r = f.run(render + " --skip-existing --stats");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (int k : {0, 1, 3}) CHECK_THAT(r.output, Contains("skipped " + frame(k) + ": it exists and records the same provenance"));
  for (int k : {2, 4, 5}) CHECK_THAT(r.output, Contains("wrote " + frame(k)));
  CHECK_THAT(r.output, !Contains("wrote " + frame(0)));
  CHECK_THAT(r.output, Contains("(quality)"));
  CHECK(inode(frame(0)) == kept[0]);  // not rewritten: a rename would give a new inode
  CHECK(inode(frame(1)) == kept[1]);
  CHECK(inode(frame(3)) == kept[2]);

  // All there: nothing rendered, no BVH built.
  const auto none = f.run(render + " --skip-existing --stats");
  CHECK(none.exit_code == 0);
  CHECK_THAT(none.output, !Contains("wrote"));
  CHECK_THAT(none.output, !Contains("bvh build"));

  // A frame that is not an image, and one made with other settings, are made again;
  // one missing frame alone takes the fast build.
  f.dir.write("seq/f_1.exr", "not an image");
  const auto flat = f.run("render " + f.scene + " --cameras " + f.cams + " -o " + out + " --frames 1:2 --shading flat --skip-existing --stats");
  INFO(flat.output);
  CHECK_THAT(flat.output, Contains("rendering " + frame(1) + " again: it cannot be read"));
  CHECK_THAT(flat.output, Contains("rendering " + frame(2) + " again: shadecast:settings: \"shading=phong\" (expected \"shading=flat\")"));
  CHECK(attribute(frame(2), "shadecast:settings").find("shading=flat") != std::string::npos);
  std::filesystem::remove(frame(1));
  const auto one = f.run("render " + f.scene + " --cameras " + f.cams + " -o " + out + " --frames 1:2 --shading flat --skip-existing --stats");
  INFO(one.output);
  CHECK_THAT(one.output, Contains("(fast)"));
  CHECK_THAT(one.output, Contains("skipped " + frame(2)));
  CHECK_THAT(one.output, Contains("wrote " + frame(1)));

  // An edited mesh changes every frame's provenance.
  const std::string old_mesh = sha256sum(f.dir.file("quad.obj"));
  f.dir.write("quad.obj", std::string(quad_obj) + "# edited\n");
  const auto edited = f.run(render + " --skip-existing");
  INFO(edited.output);
  CHECK_THAT(edited.output, Contains("rendering " + frame(0) + " again: shadecast:meshes_sha256: \"" + old_mesh +
                                     "\" (expected \"" + sha256sum(f.dir.file("quad.obj")) + "\")"));
  CHECK(attribute(frame(3), "shadecast:meshes_sha256") == sha256sum(f.dir.file("quad.obj")));

  // A band is checked as a frame is: its tile is part of its provenance.
  REQUIRE(f.run("render " + f.scene + " -o " + f.dir.file("band.exr") + " --tile 0/2 --quiet").exit_code == 0);
  const auto other = f.run("render " + f.scene + " -o " + f.dir.file("band.exr") + " --tile 1/2 --skip-existing");
  CHECK_THAT(other.output, Contains("shadecast:tile: \"0/2\" (expected \"1/2\")"));
  CHECK(attribute(f.dir.file("band.exr"), "shadecast:tile") == "1/2");
}

TEST_CASE("a frame or band made while a map was missing is made again once it is there", "[farm][skip][assemble]") {
  // Two materials, each with its own map, of the same content: which one was missing
  // is all that tells the two renders apart (their maps' hashes agree).
  Farm f;
  f.dir.write("quad.obj", "mtllib maps.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                          "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/4\n");
  f.dir.write("maps.mtl", "newmtl a\nKd 1 1 1\nmap_Kd a.png\nnewmtl b\nKd 1 1 1\nmap_Kd b.png\n");
  const PreviewImage texels{2, 2, std::vector<uint8_t>(12, 40)};
  const std::string frame = f.dir.file("f.exr");
  const std::string render = "render " + f.scene + " --missing-textures warn ";
  write_png(f.dir.file("b.png"), texels);  // a.png missing
  REQUIRE(f.run(render + "-o " + frame + " --quiet").exit_code == 0);
  CHECK(attribute(frame, "shadecast:maps_missing") == "a.png");
  REQUIRE(f.run(render + "-o " + f.dir.file("p0.exr") + " --tile 0/2 --quiet").exit_code == 0);
  write_png(f.dir.file("a.png"), texels);  // a.png there, b.png missing: the same hashes
  std::filesystem::remove(f.dir.file("b.png"));
  const auto again = f.run(render + "-o " + frame + " --skip-existing");
  INFO(again.output);
  CHECK_THAT(again.output, Contains("rendering " + frame + " again: shadecast:maps_missing: \"a.png\" (expected \"b.png\")"));
  CHECK(attribute(frame, "shadecast:maps_missing") == "b.png");
  REQUIRE(f.run(render + "-o " + f.dir.file("p1.exr") + " --tile 1/2 --quiet").exit_code == 0);
  const auto mixed = f.run("assemble " + f.dir.file("p0.exr") + " " + f.dir.file("p1.exr") + " -o " + f.dir.file("x.exr"));
  INFO(mixed.output);
  CHECK(mixed.exit_code == 1);
  CHECK_THAT(mixed.output, Contains("shadecast:maps_missing"));
  CHECK_FALSE(std::filesystem::exists(f.dir.file("x.exr")));
  // Both maps there: none missing (and one hash more), so made again once more.
  write_png(f.dir.file("b.png"), texels);
  const auto whole = f.run(render + "-o " + frame + " --skip-existing");
  INFO(whole.output);
  CHECK_THAT(whole.output, Contains("rendering " + frame + " again: shadecast:maps_sha256"));
  CHECK(attribute(frame, "shadecast:maps_missing") == "(none)");
  CHECK(f.run(render + "-o " + frame + " --skip-existing").output.find("skipped " + frame) != std::string::npos);
}

TEST_CASE("assemble: bands give the whole frame's bits in every channel, or are refused by name", "[farm][assemble]") {
  Farm f;
  const std::string settings = " --aov z,n,p,id,terms,lights --supersample 2 --quiet";
  REQUIRE(f.run("render " + f.scene + " -o " + f.dir.file("whole.exr") + settings).exit_code == 0);
  std::string parts;
  for (int i = 0; i < 5; ++i) {
    const std::string part = f.dir.file("parts/p" + std::to_string(i) + ".exr");
    REQUIRE(f.run("render " + f.scene + " -o " + part + " --tile " + std::to_string(i) + "/5" + settings).exit_code == 0);
    parts = " " + part + parts;  // any order
  }
  const auto r = f.run("assemble" + parts + " -o " + f.dir.file("out/full.exr"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const ExrBits whole = read_bits(f.dir.file("whole.exr")), full = read_bits(f.dir.file("out/full.exr"));
  CHECK(full.channels == whole.channels);
  CHECK(full.formats == whole.formats);
  CHECK(std::find(full.formats.begin(), full.formats.end(), "uint") != full.formats.end());  // id
  CHECK(full.width == 32);
  CHECK(full.height == 24);
  CHECK(full.x == 0);
  CHECK(full.y == 0);
  CHECK(full.words == whole.words);
  CHECK(full.attributes == whole.attributes);  // what the whole frame records, no tile

  const auto refused = [&](const std::string& args, const std::string& expect) {
    const auto x = f.run("assemble " + args + " -o " + f.dir.file("x.exr"));
    INFO(args << ": " << x.output);
    CHECK(x.exit_code == 1);
    CHECK_THAT(x.output, Contains(expect));
    CHECK_FALSE(std::filesystem::exists(f.dir.file("x.exr")));
  };
  const auto part = [&](int i) { return f.dir.file("parts/p" + std::to_string(i) + ".exr"); };
  refused(part(0) + " " + part(1) + " " + part(3), "bands 2/5, 4/5 missing (3 of 5 bands given)");
  refused(part(0) + " " + part(1) + " " + part(2) + " " + part(3), "band 4/5 missing");
  refused(part(0) + " " + part(1) + " " + part(2) + " " + part(3) + " " + part(4) + " " + part(2),
          part(2) + ": band 2/5 given twice, also by " + part(2));
  refused(f.dir.file("whole.exr"), "whole.exr: not a band: it has no shadecast:tile");
  refused(part(0) + " " + f.dir.file("nothere.exr"), "nothere.exr: cannot open band: No such file");
  // A stale band: rendered from another version of the mesh.
  f.dir.write("quad.obj", std::string(quad_obj) + "# edited\n");
  REQUIRE(f.run("render " + f.scene + " -o " + f.dir.file("stale/p3.exr") + " --tile 3/5" + settings).exit_code == 0);
  refused(part(0) + " " + part(1) + " " + part(2) + " " + f.dir.file("stale/p3.exr") + " " + part(4),
          f.dir.file("stale/p3.exr") + ": made by another render than " + part(0) + ": shadecast:meshes_sha256");
  // A band of another version of the scene file (the same scene, a key moved).
  std::string edited_scene = scene_text;
  edited_scene.replace(edited_scene.find("  \"ambient\""), 2, "");
  std::filesystem::create_directories(f.dir.file("other"));
  const std::string other = f.dir.write("other/s.json", edited_scene);
  f.dir.write("other/quad.obj", quad_obj);  // as the good bands' mesh was
  f.dir.write("other/quad.mtl", quad_mtl);
  REQUIRE(f.run("render " + other + " -o " + f.dir.file("stale/p4.exr") + " --tile 4/5" + settings).exit_code == 0);
  refused(part(0) + " " + part(1) + " " + part(2) + " " + part(3) + " " + f.dir.file("stale/p4.exr"),
          f.dir.file("stale/p4.exr") + ": made by another render than " + part(0) + ": shadecast:scene_sha256: \"" +
              sha256sum(other) + "\" (expected \"" + sha256sum(f.scene) + "\")");
  // A band of another split.
  REQUIRE(f.run("render " + f.scene + " -o " + f.dir.file("stale/q.exr") + " --tile 1/4" + settings).exit_code == 0);
  refused(part(0) + " " + f.dir.file("stale/q.exr"), "q.exr: band 1/4 is of another split than " + part(0) + " (of 5 bands)");
}

TEST_CASE("bands rendered at different pinned ISAs assemble to one render's bits", "[farm][assemble][same-bits]") {
  // A farm of mixed CPU generations (issue 30): each band on another Embree ISA and
  // kernel clone (SHADECAST_ISA), the lowest also with glibc's FMA and AVX2 variants of
  // libm turned off (GLIBC_TUNABLES), as on a CPU without them; the whole frame native.
  Farm f;
  const std::string settings = " --aov z,n,p,id,uv,terms,lights --supersample 2 --quiet";
  REQUIRE(f.run("render " + f.scene + " -o " + f.dir.file("whole.exr") + settings).exit_code == 0);
  std::vector<std::string> pins;
  for (const IsaName& n : isa_names)
    if (cpu_supports(n.isa)) pins.push_back(n.name);
  REQUIRE(pins.size() >= 2);  // every x86-64 CPU has sse2 and sse4.2 (x86-64-v2) at least
  std::string parts;
  const int bands = int(pins.size()) + 1;
  for (int i = 0; i < bands; ++i) {
    const std::string pin = i < int(pins.size()) ? pins[size_t(i)] : "native";
    const std::string env = "SHADECAST_ISA=" + pin + (i == 0 ? " GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-AVX512F" : "");
    const std::string part = f.dir.file("parts/p" + std::to_string(i) + ".exr");
    const auto r = testing::run_shadecast("render " + f.scene + " -o " + part + " --tile " + std::to_string(i) + "/" +
                                              std::to_string(bands) + settings,
                                          f.dir, env);
    INFO(env << ": " << r.output);
    REQUIRE(r.exit_code == 0);
    parts += " " + part;
  }
  const auto r = f.run("assemble" + parts + " -o " + f.dir.file("full.exr"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const ExrBits whole = read_bits(f.dir.file("whole.exr")), full = read_bits(f.dir.file("full.exr"));
  CHECK(full.channels == whole.channels);
  CHECK(full.words == whole.words);
  CHECK(full.attributes == whole.attributes);  // the ISA is not provenance: it changes no pixel
}

TEST_CASE("assemble_bands composes rows and keeps 32-bit ids, and write_exr and read_exr keep them", "[farm][assemble]") {
  // A 3 x 7 frame of two channels (float, uint32) in 3 bands; pixel (x, y) holds x + 10 y
  // and an id past float's exact integers.
  const int w = 3, h = 7, n = 3;
  const auto value = [](int x, int y, int c) { return c == 0 ? uint32_t(x + 10 * y) : uint32_t(16777217 + x + 7 * y); };
  std::vector<Image> parts;
  std::vector<std::string> names;
  for (int i = n - 1; i >= 0; --i) {
    Image p;
    p.full_width = p.width = w;
    p.full_height = h;
    p.y0 = int(int64_t(h) * i / n);  // the rows tile_of gives: 0-2, 2-4, 4-7
    p.height = int(int64_t(h) * (i + 1) / n) - p.y0;
    p.channels = {{"R", ChannelType::float32}, {"id", ChannelType::uint32}};
    p.compression = "zip";
    p.attributes = {{"shadecast:scene_sha256", "abc"}, {"shadecast:tile", std::to_string(i) + "/3"}};
    for (int y = p.y0; y < p.y0 + p.height; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 2; ++c) p.words.push_back(value(x, y, c));
    parts.push_back(p);
    names.push_back("band" + std::to_string(i));
  }
  const Image whole = assemble_bands(parts, names);
  CHECK(whole.width == w);
  CHECK(whole.height == h);
  CHECK(whole.compression == "zip");
  CHECK(whole.attributes == ImageMetadata{{"shadecast:scene_sha256", "abc"}});
  REQUIRE(whole.words.size() == size_t(w * h * 2));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 2; ++c) CHECK(whole.words[size_t((y * w + x) * 2 + c)] == value(x, y, c));

  testing::TempDir dir;
  write_exr(dir.file("w.exr"), whole);
  const Image back = read_exr(dir.file("w.exr"), true);
  CHECK(back.words == whole.words);
  CHECK(back.channels == whole.channels);
  CHECK(back.compression == "zip");
  CHECK(back.attributes == whole.attributes);
  CHECK(read_exr(dir.file("w.exr"), false).words.empty());

  // A band whose data window is not its rows, and one made otherwise.
  std::vector<Image> shifted = parts;
  shifted[0].y0 -= 1;
  CHECK_THROWS_WITH(assemble_bands(shifted, names), Contains("band2: band 2/3 should hold rows [4, 7) of the frame; it holds [3, 6)"));
  std::vector<Image> stale = parts;
  stale[1].attributes[0].value = "abd";
  CHECK_THROWS_WITH(assemble_bands(stale, names),
                    Contains("band1: made by another render than band2: shadecast:scene_sha256: \"abd\" (expected \"abc\")"));
}

TEST_CASE("provenance_difference compares every shadecast attribute but the BVH build", "[farm][provenance]") {
  const ImageMetadata a = {{"shadecast:version", "1"}, {"shadecast:bvh", "fast"}, {"shadecast:settings", "x=1 y=2"}};
  ImageMetadata b = a;
  b[1].value = "quality";
  CHECK(provenance_difference(a, b).empty());
  b[2].value = "x=1 y=3";
  CHECK(provenance_difference(a, b) == "shadecast:settings: \"y=3\" (expected \"y=2\")");
  CHECK(provenance_difference(a, {a[0], a[1]}) == "has no shadecast:settings");
  ImageMetadata extra = a;
  extra.push_back({"shadecast:tile", "0/2"});
  CHECK(provenance_difference(a, extra) == "has shadecast:tile \"0/2\" (expected none)");
  CHECK(provenance_difference(a, extra, {"shadecast:tile"}).empty());
}
