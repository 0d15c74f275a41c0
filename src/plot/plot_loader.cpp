// pbtune_plot without PLplot: the file-format checks and the loader of the plot module
// (plot_module.hpp), which draws. Without the module, or without PLplot's libraries, a plot
// option fails with one line naming what is missing and the Debian packages that provide it;
// nothing else needs either.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <system_error>

#include "palette.hpp"
#include "pbtune/error.hpp"
#include "pbtune/io/files.hpp"
#include "pbtune/plot/plot.hpp"
#include "plot_module.hpp"

namespace pbtune::plot {

namespace {

std::string Extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::string DriverFolder() {
  const char* env = std::getenv("PLPLOT_DRV_DIR");
  return env && *env ? std::string(env) : std::string(PBTUNE_PLPLOT_DRV_DIR);
}

// Where the module is: $PBTUNE_PLOT_MODULE, else next to the executable (the build tree), else
// <prefix>/<libdir>/pbtune for an executable in <prefix>/bin (the install tree).
std::string ModulePath() {
  const char* env = std::getenv("PBTUNE_PLOT_MODULE");
  if (env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return PBTUNE_PLOT_MODULE_FILE;
  const std::filesystem::path beside = exe.parent_path() / PBTUNE_PLOT_MODULE_FILE;
  if (std::filesystem::exists(beside, ec)) return beside.string();
  return (exe.parent_path().parent_path() / PBTUNE_INSTALL_LIBDIR / "pbtune" /
          PBTUNE_PLOT_MODULE_FILE)
      .string();
}

std::mutex module_mutex;
PbtunePlotDraw module_draw = nullptr;

// Loads the module once; throws InputError "<option>: ..." naming the module, why it does not
// load and the packages.
PbtunePlotDraw LoadModule(const std::string& option) {
  const std::lock_guard<std::mutex> lock(module_mutex);
  if (module_draw != nullptr) return module_draw;
  const std::string path = ModulePath();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError(option + ": plotting needs pbtune's plot module " + path +
                     ", which does not load (" + (why ? why : "unknown reason") +
                     "); it needs PLplot: Debian packages libplplot17 and libplplotcxx15 "
                     "(plplot-driver-cairo for PNG); PBTUNE_PLOT_MODULE names another module");
  }
  module_draw = reinterpret_cast<PbtunePlotDraw>(dlsym(handle, PBTUNE_PLOT_DRAW_SYMBOL));
  if (module_draw == nullptr) {
    throw InputError(option + ": " + path + " is not pbtune's plot module (no " +
                     PBTUNE_PLOT_DRAW_SYMBOL + ")");
  }
  return module_draw;  // loaded for the process' lifetime
}

PbtunePlotDraw Module() { return LoadModule("plot"); }

}  // namespace

std::string PaletteColour(int index) {
  const int* c = kPalette[((index % 10) + 10) % 10];
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", c[0], c[1], c[2]);
  return buf;
}

std::string DeviceFor(const std::string& option, const std::string& path) {
  const std::string e = Extension(path);
  if (e == ".png") return "pngcairo";
  if (e == ".svg") return "svg";
  throw InputError(option + ": " + path + ": a plot file name ends in .png or .svg, not '" + e +
                   "'");
}

void CheckPlotDevice(const std::string& option, const std::string& path) {
  const std::string device = DeviceFor(option, path);
  LoadModule(option);
  const std::string driver = device == "svg" ? "svg" : "cairo";
  const std::string package =
      device == "svg" ? "libplplot17 (with libplplot-dev)" : "plplot-driver-cairo";
  const std::string folder = DriverFolder();
  const std::string missing = option + ": plotting to " + path + " needs PLplot's " + device +
                              " driver, which is not installed in " + folder + " (Debian package " +
                              package + "; PLPLOT_DRV_DIR chooses the folder)";
  // The description lists the devices a driver provides, one "name:..." per line.
  std::ifstream info(folder + "/" + driver + ".driver_info");
  bool listed = false;
  for (std::string line; std::getline(info, line);)
    listed = listed || line.rfind(device + ":", 0) == 0;
  if (!listed) throw InputError(missing);
  void* handle = dlopen((folder + "/" + driver + ".so").c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError(missing.substr(0, missing.find(", which")) +
                     ", whose library does not load: " + (why ? why : "unknown reason") +
                     " (Debian package " + package + ")");
  }
  dlclose(handle);
}

void WritePlot(const Figure& figure, const std::string& path) {
  const std::string device = DeviceFor("plot", path);
  if (figure.axes.empty()) throw InputError("plot: " + path + ": the figure has no axes");
  if (figure.rows < 1 || figure.cols < 1 ||
      figure.rows * figure.cols < static_cast<int>(figure.axes.size())) {
    throw InputError("plot: " + path + ": " + std::to_string(figure.axes.size()) +
                     " axes do not fit a " + std::to_string(figure.rows) + " x " +
                     std::to_string(figure.cols) + " grid");
  }
  const std::string tmp = TemporaryPath(path);
  std::string error;
  if (Module()(&figure, device.c_str(), tmp.c_str(), &error) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw InputError(error);  // the module's message, as "plot: ..."
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path + ": cannot write the plot (" + ec.message() + ")");
  }
}

std::string RenderSvgElement(const Figure& figure) {
  const std::string path = (std::filesystem::temp_directory_path() / "pbtune_figure.svg").string();
  CheckPlotDevice("report", path);
  const std::string tmp = TemporaryPath(path);  // unique per process
  WritePlot(figure, tmp + ".svg");
  std::ifstream in(tmp + ".svg");
  std::stringstream buf;
  buf << in.rdbuf();
  std::error_code ec;
  std::filesystem::remove(tmp + ".svg", ec);
  std::string svg = buf.str();
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) throw InputError("report: the svg driver wrote no <svg> element");
  svg = svg.substr(start);
  for (const char* attr :
       {"xmlns=\"http://www.w3.org/2000/svg\"", "xmlns:xlink=\"http://www.w3.org/1999/xlink\""}) {
    const std::size_t at = svg.find(attr);
    if (at != std::string::npos) svg.erase(at, std::string(attr).size());
  }
  return svg;
}

}  // namespace pbtune::plot
