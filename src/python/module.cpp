// SPDX-License-Identifier: Apache-2.0
// The binding under the Python package `shadecast` (python/shadecast/__init__.py, which
// turns its arguments into these calls; docs/python.md). Only the library's API
// (shadecast.h) is used. A render's pixels are handed to numpy without a copy: the
// Framebuffer is moved into a capsule that every array of the result keeps alive, and
// each AOV and layer is a view (layers are interleaved per pixel: strided views).
#include <cerrno>
#include <chrono>
#include <cstring>
#include <future>
#include <thread>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "shadecast/shadecast.h"

namespace py = pybind11;
namespace api = shadecast::api;
using shadecast::Framebuffer;

namespace {

using Options = std::vector<std::pair<std::string, std::string>>;

// The framebuffer's arrays as numpy views of `owner`'s memory (H, W[, channels]).
template <class T>
py::array view(const py::capsule& owner, const T* data, const Framebuffer& fb, ssize_t channels, ssize_t pixel_stride) {
  const ssize_t item = sizeof(T), h = fb.height, w = fb.width;
  std::vector<ssize_t> shape{h, w}, strides{w * pixel_stride * item, pixel_stride * item};
  if (channels > 0) {
    shape.push_back(channels);
    strides.push_back(item);
  }
  return py::array(py::dtype::of<T>(), shape, strides, data, owner);
}

py::dict frame_dict(Framebuffer&& frame) {
  auto* fb = new Framebuffer(std::move(frame));
  const py::capsule owner(fb, [](void* p) { delete static_cast<Framebuffer*>(p); });
  py::dict out;
  out["rgba"] = view(owner, fb->rgba.data(), *fb, 4, 4);
  static_assert(sizeof(shadecast::Vec3) == 3 * sizeof(float) && sizeof(shadecast::Rgb) == 3 * sizeof(float));
  // Every AOV of aov_table the frame holds, under its channel's name ("Z", "N", "id",
  // "ambient", "light.<name>"): the sampled ones as (H, W[, 3]) arrays of their type, the
  // layers as strided (H, W, 3) float views of the interleaved layer array.
  const ssize_t layers = ssize_t(fb->layer_set.count());
  const float* first = fb->layers.empty() ? nullptr : &fb->layers.data()->r;
  size_t term = 0;
  for (const shadecast::AovInfo& info : shadecast::aov_table) {
    const bool asked = fb->aovs.*info.flag;
    const ssize_t channels = info.components == 1 ? 0 : info.components;
    if (info.kind == shadecast::AovKind::sampled && asked) {
      const void* words = fb->sampled_words(info);
      out[info.channel] = info.type == shadecast::ChannelType::uint32
                              ? view(owner, static_cast<const uint32_t*>(words), *fb, channels, info.components)
                              : view(owner, static_cast<const float*>(words), *fb, channels, info.components);
    } else if (info.kind == shadecast::AovKind::term && fb->layer_set.terms) {
      const size_t layer = term++;
      if (asked) out[info.channel] = view(owner, first + 3 * layer, *fb, 3, 3 * layers);
    } else if (info.kind == shadecast::AovKind::lights) {
      for (size_t l = 0; l < fb->layer_set.lights; ++l)
        out[py::str(std::string(info.channel) + "." + fb->light_names[l])] =
            view(owner, first + 3 * (fb->layer_set.light_offset() + l), *fb, 3, 3 * layers);
    }
  }
  // Where the pixels sit in the whole image (a crop's data window).
  out["window"] = py::make_tuple(fb->x0, fb->y0, fb->full_width, fb->full_height);
  return out;
}

py::dict stats_dict(const api::RenderStats& s) {
  using py::literals::operator""_a;
  return py::dict("kernel"_a = s.kernel, "isa"_a = s.isa, "features"_a = s.features_json, "prepass_s"_a = s.prepass_s,
                  "trace_shade_s"_a = s.trace_shade_s, "nonfinite_pixels"_a = s.nonfinite_pixels);
}

// An (H, W, 4) float32 array as a framebuffer's RGBA (what validate_image reads).
Framebuffer framebuffer_of(const py::array_t<float, py::array::c_style | py::array::forcecast>& rgba) {
  if (rgba.ndim() != 3 || rgba.shape(2) != 4)
    throw shadecast::InputError("validate: image: expected an (H, W, 4) RGBA array");
  Framebuffer fb(int(rgba.shape(1)), int(rgba.shape(0)), shadecast::AovSet{});
  std::copy(rgba.data(), rgba.data() + rgba.size(), fb.rgba.begin());
  return fb;
}

// The package's exception for a file that does not exist (shadecast.FileNotFound: a
// shadecast.Error and a FileNotFoundError), which __init__.py defines and hands over.
py::object& file_not_found() {
  static py::object* cls = new py::object();  // never destroyed: Python may outlive static destructors
  return *cls;
}

// "scene.json: cannot open the OBJ file: No such file or directory" (base/input_file.h's
// message, the command line's): that file does not exist. Raised as file_not_found()
// with the message unchanged and the file as .filename; false for any other message.
bool raise_file_not_found(const std::string& what) {
  static const std::string missing = std::string(": ") + std::strerror(ENOENT);
  const size_t open = what.find(": cannot open ");
  if (!file_not_found() || open == std::string::npos || !what.ends_with(missing)) return false;
  py::object e = file_not_found()(what);
  e.attr("errno") = ENOENT;
  e.attr("filename") = what.substr(0, open);
  PyErr_SetObject(file_not_found().ptr(), e.ptr());
  return true;
}

// A LoadOptions from the package's arguments (load_scene's and parse_scene's).
api::LoadOptions load_options(const Options& sets, const std::string& normals, const std::string& missing_textures) {
  return {sets, normals, missing_textures};
}

py::object json_module() { return py::module_::import("json"); }
// A dict or list as JSON text for the library (NaN refused: the scene format takes none).
std::string json_text(const py::object& value) {
  using py::literals::operator""_a;
  return py::str(json_module().attr("dumps")(value, "allow_nan"_a = false));
}

// Runs `work` (which releases the GIL); a failure that a pending signal caused (Ctrl-C:
// the library's handler stops the render between tiles, or fails the write) is
// Python's KeyboardInterrupt, raised by Python's own handler, not shadecast.Error.
template <class F>
auto interruptible(F&& work) {
  try {
    return work();
  } catch (const py::error_already_set&) {
    throw;
  } catch (...) {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    throw;
  }
}

// Runs `work` on a thread of its own while this one, every 10 ms, takes the GIL and runs
// Python's signal handlers (PyErr_CheckSignals): a handler that raises (Ctrl-C's
// KeyboardInterrupt, or an alarm's own exception) stops the render within a tile and
// every write before its rename, and its exception is what the call raises, with no
// output replaced (api::interrupt_unless_committed). Without this, a handler of a signal
// the library does not watch ran only when a long render had returned.
template <class F>
auto with_python_signals(F&& work) {
  std::packaged_task<decltype(work())()> task(std::forward<F>(work));
  auto done = task.get_future();
  const unsigned since = api::start_interruptible_work();
  bool raised = false;
  {
    py::gil_scoped_release unlocked;
    std::thread runner(std::move(task));
    while (!raised && done.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready) {
      py::gil_scoped_acquire locked;
      raised = api::interrupt_unless_committed([] { return PyErr_CheckSignals() != 0; }, since);
    }
    runner.join();  // an interrupted render stops within a tile
  }
  if (raised) throw py::error_already_set();  // the handler's exception, still pending
  return done.get();                          // the result, or the work's own error
}

// A validation run without the GIL (it renders, and OpenGL may), as (held, report JSON).
template <class Judge>
std::pair<bool, std::string> verdict(Judge&& judge) {
  py::gil_scoped_release unlocked;
  const api::Validation v = judge();
  return {v.held, v.json};
}

}  // namespace

// The module's one registration list (a function per binding, each a few lines): about
// 80 lines because it is a list, read top to bottom, not a procedure to split.
PYBIND11_MODULE(_shadecast, m) {
  using py::literals::operator""_a;
  m.doc() = "shadecast's binding (use the package: import shadecast)";
  // Python survives SIGINT (KeyboardInterrupt): the library's handler, chained before
  // Python's, removes half-written files and stops a render between tiles.
  api::watch_signals();
  m.attr("__version__") = api::version();
  m.attr("DEFAULT_MAX_ERROR") = shadecast::default_max_error;
  m.attr("DEFAULT_EXR_COMPRESSION") = shadecast::default_exr_compression;

  // One exception type for what the command line reports as "shadecast: error: ...",
  // with the same message.
  static py::exception<shadecast::InputError> error(m, "Error", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::runtime_error& e) {  // InputError, and files that cannot be read or written
      if (!raise_file_not_found(e.what())) PyErr_SetString(error.ptr(), e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  m.def("set_file_not_found", [](py::object cls) { file_not_found() = std::move(cls); });

  // The camera and lights as the scene format's dicts; assigning one replaces this
  // object's scene with a new value sharing the geometry and BVH (api::Scene::with_camera):
  // the scene a render in another thread holds is not changed (render takes a copy).
  py::class_<api::Scene>(m, "Scene", "A loaded, prepared scene: render it many ways")
      .def_property_readonly("path", &api::Scene::path)
      .def_property_readonly("light_names", &api::Scene::light_names)
      .def_property(
          "camera", [](const api::Scene& s) { return json_module().attr("loads")(s.camera_json()); },
          [](api::Scene& s, const py::object& camera) {
            s = s.with_camera(json_text(camera));
          },
          "The camera as the scene format's dict (position, look_at, up, fov_y, width, height); assign one "
          "to move it without reloading")
      .def_property(
          "lights", [](const api::Scene& s) { return json_module().attr("loads")(s.lights_json()); },
          [](api::Scene& s, const py::object& lights) {
            s = s.with_lights(json_text(lights));
          },
          "The lights as the scene format's list of dicts; assign a list to relight without reloading")
      .def(
          "with_camera",
          [](const api::Scene& s, const py::object& camera) {
            return s.with_camera(json_text(camera));
          },
          py::arg("camera"), "A new Scene with this camera, sharing this one's geometry and BVH")
      .def(
          "with_lights",
          [](const api::Scene& s, const py::object& lights) {
            return s.with_lights(json_text(lights));
          },
          py::arg("lights"), "A new Scene with these lights, sharing this one's geometry and BVH")
      .def("describe", &api::Scene::describe, "What `shadecast info` prints")
      .def("summary", &api::Scene::summary, "One line: the path, the counts and the settings")
      .def("__repr__", [](const api::Scene& s) { return "<shadecast.Scene " + s.summary() + ">"; });

  m.def(
      "load_scene",
      [](const std::string& path, const Options& sets, const std::string& normals, const std::string& missing) {
        return api::load_scene(path, load_options(sets, normals, missing));
      },
      py::arg("path"), py::arg("sets"), py::arg("normals"), py::arg("missing_textures"),
      py::call_guard<py::gil_scoped_release>());
  m.def(
      "parse_scene",
      [](const std::string& json, const std::string& path, const Options& sets, const std::string& normals,
         const std::string& missing) { return api::parse_scene(json, path, load_options(sets, normals, missing)); },
      py::arg("json"), py::arg("path"), py::arg("sets"), py::arg("normals"), py::arg("missing_textures"),
      py::call_guard<py::gil_scoped_release>());
  m.def("option_table", [] {
    py::list out;
    for (const api::OptionInfo& o : api::option_table())
      out.append(py::dict("name"_a = o.name, "help"_a = o.help, "value_form"_a = o.value_form,
                          "default"_a = o.default_text, "load"_a = o.load));
    return out;
  });
  m.def("check_outputs", &api::check_outputs, py::arg("scene"), py::arg("outputs"));
  m.def("check_exposure", &api::check_exposure, py::arg("stops"));
  m.def(
      "to_srgb8",
      [](const py::array_t<float, py::array::c_style | py::array::forcecast>& linear, double exposure) {
        py::array_t<uint8_t> codes(std::vector<ssize_t>(linear.shape(), linear.shape() + linear.ndim()));
        api::to_srgb8(linear.data(), size_t(linear.size()), codes.mutable_data(), exposure);
        return codes;
      },
      py::arg("linear"), py::arg("exposure"));

  m.def(
      "render",
      [](api::Scene scene, const Options& options, const std::vector<std::string>& outputs,
         const std::string& compression, double exposure) {
        api::RenderStats stats;
        Framebuffer fb = interruptible([&] {
          return with_python_signals([&] {  // the render runs on TBB's threads, not Python's
            const shadecast::RenderSettings settings = api::with_options(scene.settings(), options);
            Framebuffer f = api::render(scene, settings, &stats);
            // With the provenance the command line records (the scene's --set keys included).
            if (!outputs.empty()) {
              const shadecast::Image image = api::to_image(f, scene, settings, compression);
              for (const std::string& path : outputs) api::write_image(path, image, exposure);
            }
            return f;
          });
        });
        py::dict out = frame_dict(std::move(fb));
        return py::make_tuple(out, stats_dict(stats));
      },
      py::arg("scene"), py::arg("options"), py::arg("outputs"), py::arg("compression"), py::arg("exposure"));

  m.def(
      "validate_file",
      [](api::Scene scene, const Options& options, const std::string& image, double max_error) {
        return verdict([&] { return api::validate_image(scene, api::with_options(scene.settings(), options), image, max_error); });
      },
      py::arg("scene"), py::arg("options"), py::arg("image"), py::arg("max_error"));
  m.def(
      "validate_pixels",
      [](api::Scene scene, const Options& options,
         const py::array_t<float, py::array::c_style | py::array::forcecast>& rgba, double max_error) {
        const Framebuffer fb = framebuffer_of(rgba);
        return verdict([&] { return api::validate_image(scene, api::with_options(scene.settings(), options), fb, max_error); });
      },
      py::arg("scene"), py::arg("options"), py::arg("rgba"), py::arg("max_error"));
  m.def(
      "validate_raster",
      [](api::Scene scene, const Options& options, const std::vector<std::string>& modes, double max_error) {
        return verdict([&] { return api::validate_raster(scene, api::with_options(scene.settings(), options), modes, max_error); });
      },
      py::arg("scene"), py::arg("options"), py::arg("modes"), py::arg("max_error"));
}
