// The Python module `penumbra`: the public API (api/penumbra.h) with numpy
// arrays. The GIL is released while rendering or solving; the progress
// callback takes it back to look for Ctrl-C, which cancels.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <penumbra/penumbra.h>

#include <atomic>
#include <stdexcept>

namespace py = pybind11;
namespace pa = penumbra::api;

namespace {

template <class T>
T unwrap(pa::Result<T> r) {
  if (!r) throw std::runtime_error(r.message());
  return std::move(r.value());
}

py::array_t<float> floats(const std::vector<float>& v, std::vector<py::ssize_t> shape) {
  py::array_t<float> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
py::array_t<double> doubles(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// Ctrl-C while the work runs: the progress callback, with the GIL taken
/// back, asks Python whether a signal arrived and cancels when one did.
struct Interruptible {
  pa::CancelToken token;
  std::atomic<bool> interrupted{false};
  std::shared_ptr<py::error_already_set> failure;  // raised by the progress callback; it cancels the work
  void poll() {
    if (interrupted.load()) return;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      token.cancel();
    }
  }
  void raiseIfInterrupted() {
    if (failure) throw *failure;
    if (interrupted.load()) throw py::error_already_set();
  }
};

py::dict imageDict(const pa::Image& im) {
  py::dict d;
  d["image"] = floats(im.rgb, {im.height, im.width, 3});
  py::dict aovs;
  for (const pa::Layer& l : im.aovs) aovs[py::str(l.name)] = floats(l.pixels, {im.height, im.width, l.channels});
  d["aovs"] = aovs;
  d["partial"] = im.partial;
  d["samples"] = im.samples;
  d["stats"] = im.statsJson;
  return d;
}

py::dict render(const pa::Scene& scene, const std::string& integrator, int spp, int maxDepth, std::int64_t seed,
                const std::string& aovs, int threads, const std::string& device, double timeLimit,
                std::optional<pa::CancelToken> cancel, const py::object& progress) {
  pa::RenderOptions o;
  o.integrator = integrator;
  o.spp = spp;
  o.maxDepth = maxDepth;
  o.seed = seed;
  o.aovs = aovs;
  o.threads = threads;
  o.device = device == "cuda" ? pa::Device::Cuda : pa::Device::Cpu;
  o.timeLimitSeconds = timeLimit;
  Interruptible interrupt;
  if (cancel) interrupt.token = *cancel;
  o.cancel = interrupt.token;
  o.progress = [&](double fraction) {
    interrupt.poll();
    if (progress.is_none()) return;
    py::gil_scoped_acquire gil;
    if (interrupt.failure) return;
    try {
      progress(fraction);
    } catch (py::error_already_set& e) {
      interrupt.failure = std::make_shared<py::error_already_set>(std::move(e));
      interrupt.token.cancel();
    }
  };
  pa::Result<pa::Image> r = [&] {
    py::gil_scoped_release nogil;
    return pa::render(scene, o);
  }();
  interrupt.raiseIfInterrupted();
  return imageDict(unwrap(std::move(r)));
}

py::dict radiosity(const pa::Scene& scene, const std::string& formFactors, const std::string& solver, double tolerance,
                   int maxIterations, double maxElementArea, std::int64_t seed, bool keepFormFactors, bool image,
                   std::optional<pa::CancelToken> cancel) {
  pa::RadiosityOptions o;
  o.formFactors = formFactors;
  o.solver = solver;
  o.tolerance = tolerance;
  o.maxIterations = maxIterations;
  o.maxElementArea = maxElementArea;
  o.seed = seed;
  o.keepFormFactors = keepFormFactors;
  o.image = image;
  Interruptible interrupt;
  if (cancel) interrupt.token = *cancel;
  o.cancel = interrupt.token;
  o.progress = [&](int, double) { interrupt.poll(); };
  pa::Result<pa::Radiosity> r = [&] {
    py::gil_scoped_release nogil;
    return pa::solveRadiosity(scene, o);
  }();
  interrupt.raiseIfInterrupted();
  auto s = std::make_shared<pa::Radiosity>(unwrap(std::move(r)));
  const auto n = py::ssize_t(s->size());
  py::dict d;
  d["centres"] = doubles(s->centres, {n, 3});
  d["normals"] = doubles(s->normals, {n, 3});
  d["areas"] = doubles(s->areas, {n});
  d["B"] = doubles(s->radiosity, {n, 3});
  d["E"] = doubles(s->emission, {n, 3});
  d["rho"] = doubles(s->reflectance, {n, 3});
  d["patches"] = py::array_t<std::uint32_t>(n, s->patches.data());
  const auto k = py::ssize_t(s->history.size());
  py::array_t<int> iterationNumbers(k);
  py::array_t<double> residuals(k), unshot(k), seconds(k);
  for (py::ssize_t i = 0; i < k; ++i) {
    iterationNumbers.mutable_at(i) = s->history[std::size_t(i)].iteration;
    residuals.mutable_at(i) = s->history[std::size_t(i)].residual;
    unshot.mutable_at(i) = s->history[std::size_t(i)].unshot;
    seconds.mutable_at(i) = s->history[std::size_t(i)].seconds;
  }
  d["iteration_numbers"] = iterationNumbers;
  d["residuals"] = residuals;
  d["unshot"] = unshot;
  d["iteration_seconds"] = seconds;
  d["iterations"] = s->iterations;
  d["residual"] = s->residual;
  d["converged"] = s->converged;
  d["partial"] = s->partial;
  d["emitted"] = s->emitted;
  d["absorbed"] = s->absorbed;
  d["escaped"] = s->escaped;
  d["stats"] = s->statsJson;
  if (s->image) d["image"] = imageDict(*s->image)["image"];
  d["form_factor_row"] = py::cpp_function([s](std::size_t i) {
    std::vector<double> row = unwrap(s->formFactorRow(i));
    return doubles(row, {py::ssize_t(row.size())});
  });
  return d;
}

}  // namespace

PYBIND11_MODULE(penumbra, m) {
  m.doc() = "Penumbra: scenes, renders and radiosity solutions as numpy arrays (docs/embedding.md)";
  m.attr("__version__") = pa::version();
  py::register_exception<std::runtime_error>(m, "Error", PyExc_ValueError);

  py::class_<pa::CancelToken>(m, "CancelToken")
      .def(py::init<>())
      .def("cancel", &pa::CancelToken::cancel)
      .def_property_readonly("cancelled", &pa::CancelToken::cancelled);

  py::class_<pa::Scene>(m, "Scene")
      .def_property_readonly("width", &pa::Scene::width)
      .def_property_readonly("height", &pa::Scene::height)
      .def_property_readonly("warnings", &pa::Scene::warnings);

  m.def("load_file", [](const std::string& file, std::vector<std::string> overrides) {
    return unwrap(pa::Scene::load(file, overrides));
  }, py::arg("file"), py::arg("overrides") = std::vector<std::string>{}, "Reads a scene file; overrides are --set KEY=VALUE");
  m.def("load_string", [](const std::string& json, const std::string& name, std::vector<std::string> overrides) {
    return unwrap(pa::Scene::parse(json, name, overrides));
  }, py::arg("json"), py::arg("name") = "scene.json", py::arg("overrides") = std::vector<std::string>{});

  py::class_<pa::SceneBuilder>(m, "SceneBuilder")
      .def(py::init<>())
      .def("camera", [](pa::SceneBuilder& b, pa::Vec3 eye, pa::Vec3 at, pa::Vec3 up, double fov, int w, int h) -> pa::SceneBuilder& {
        return b.camera(eye, at, up, fov, w, h);
      }, py::arg("eye"), py::arg("look_at"), py::arg("up"), py::arg("fov_y"), py::arg("width"), py::arg("height"),
         py::return_value_policy::reference_internal)
      .def("set", &pa::SceneBuilder::set, py::return_value_policy::reference_internal)
      .def("material", &pa::SceneBuilder::material, py::arg("name"), py::arg("diffuse"),
           py::arg("emission") = pa::Vec3{0, 0, 0}, py::return_value_policy::reference_internal)
      .def("material_json", &pa::SceneBuilder::materialJson, py::return_value_policy::reference_internal)
      .def("polygon", [](pa::SceneBuilder& b, const std::string& name, const std::string& material,
                         py::array_t<double, py::array::c_style | py::array::forcecast> v) -> pa::SceneBuilder& {
        return b.polygon(name, material, {v.data(), std::size_t(v.size())});
      }, py::return_value_policy::reference_internal)
      .def("sphere", &pa::SceneBuilder::sphere, py::return_value_policy::reference_internal)
      .def("box", &pa::SceneBuilder::box, py::return_value_policy::reference_internal)
      .def("object_json", &pa::SceneBuilder::objectJson, py::return_value_policy::reference_internal)
      .def("mesh", [](pa::SceneBuilder& b, const std::string& name, const std::string& material,
                      py::array_t<float, py::array::c_style | py::array::forcecast> vertices,
                      py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast> indices) -> pa::SceneBuilder& {
        return b.mesh(name, material, {vertices.data(), std::size_t(vertices.size())},
                      {indices.data(), std::size_t(indices.size())});
      }, py::return_value_policy::reference_internal)
      .def("point_light", &pa::SceneBuilder::pointLight, py::return_value_policy::reference_internal)
      .def("light_json", &pa::SceneBuilder::lightJson, py::return_value_policy::reference_internal)
      .def("json", &pa::SceneBuilder::json)
      .def("build", [](const pa::SceneBuilder& b) { return unwrap(b.build()); });

  m.def("render", &render, py::arg("scene"), py::kw_only(), py::arg("integrator") = "", py::arg("spp") = 0,
        py::arg("max_depth") = -1, py::arg("seed") = -1, py::arg("aovs") = "", py::arg("threads") = 0,
        py::arg("device") = "cpu", py::arg("time_limit") = 0.0, py::arg("cancel") = py::none(),
        py::arg("progress") = py::none(),
        "Renders the scene on device \"cpu\" or \"cuda\": a dict with 'image' (float32, H x W x 3), 'aovs', "
        "'partial', 'samples', 'stats'; progress(fraction) is called as samples are done, Ctrl-C or cancel stops "
        "the render with the samples done");
  m.def("radiosity", &radiosity, py::arg("scene"), py::kw_only(), py::arg("form_factors") = "", py::arg("solver") = "",
        py::arg("tolerance") = -1.0, py::arg("max_iterations") = -1, py::arg("max_element_area") = -1.0,
        py::arg("seed") = -1, py::arg("keep_form_factors") = false, py::arg("image") = false,
        py::arg("cancel") = py::none(),
        "Solves the scene's radiosity: a dict of numpy arrays (centres, normals, areas, B, E, rho, residuals) and more");
}
