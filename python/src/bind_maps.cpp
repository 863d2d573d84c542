// Maps: load_map / save_map (map_io.h), the metadata of a metric map (MapMetadata), NumPy arrays
// of cell codes, and ROS OccupancyGrid data (occupancy_grid.h).
#include <filesystem>

#include "common.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/occupancy_grid.h"

namespace hfgrid::python {

namespace {

std::string mode_name(RosMapMode mode) {
  switch (mode) {
    case RosMapMode::Trinary: return "trinary";
    case RosMapMode::Scale: return "scale";
    case RosMapMode::Raw: return "raw";
  }
  return "trinary";
}

RosMapMode parse_mode(const std::string& text) {
  if (text == "trinary") return RosMapMode::Trinary;
  if (text == "scale") return RosMapMode::Scale;
  if (text == "raw") return RosMapMode::Raw;
  throw InputError("mode: '" + text + "' is not one of trinary|scale|raw (map_server's modes)");
}

std::vector<int> periodic_axes(const Grid& g) {
  std::vector<int> out;
  for (int a = 0; a < g.dims(); ++a)
    if (g.shape().periodic(a)) out.push_back(a);
  return out;
}

bool is_yaml(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".yaml" || ext == ".yml";
}

}  // namespace

void bind_maps(py::module_& m) {
  py::class_<MapMetadata>(
      m, "MapMetadata",
      "What a map file says beyond its cells (map_io.h): a ROS map's resolution and origin.")
      .def(py::init<>())
      .def_readwrite("path", &MapMetadata::path, "the file that was loaded")
      .def_readwrite("format", &MapMetadata::format, "movingai, ros, pgm, png, npy (or occupancy)")
      .def_readwrite("metric", &MapMetadata::metric, "true when resolution and origin are given")
      .def_readwrite("resolution_m", &MapMetadata::resolution_m, "metres per cell")
      .def_readwrite("origin", &MapMetadata::origin,
                     "x, y (metres), yaw (radians) of the lower-left corner of the lower-left cell")
      .def_readwrite("image", &MapMetadata::image, "ROS image file")
      .def_readwrite("occupied_thresh", &MapMetadata::occupied_thresh)
      .def_readwrite("free_thresh", &MapMetadata::free_thresh)
      .def_readwrite("negate", &MapMetadata::negate)
      .def_property(
          "mode", [](const MapMetadata& md) { return mode_name(md.mode); },
          [](MapMetadata& md, const std::string& text) { md.mode = parse_mode(text); }, "trinary|scale|raw")
      .def_readwrite("unknown_cells", &MapMetadata::unknown_cells)
      .def("cell_to_world", &MapMetadata::cell_to_world, py::arg("x"), py::arg("y"), py::arg("height_cells"),
           "Metres of a point in cell coordinates (cell centres at integers) of a map of height_cells rows.")
      .def("world_to_cell", &MapMetadata::world_to_cell, py::arg("x_m"), py::arg("y_m"),
           py::arg("height_cells"),
           "Continuous cell coordinates of a metric point (the inverse of cell_to_world).")
      .def(
          "cell_at_world",
          [](const MapMetadata& md, double x_m, double y_m, Index width_cells,
             Index height_cells) -> std::optional<std::pair<Index, Index>> {
            const auto c = md.cell_at_world(x_m, y_m, width_cells, height_cells);
            if (!c) return std::nullopt;
            return std::pair<Index, Index>((*c)[0], (*c)[1]);
          },
          py::arg("x_m"), py::arg("y_m"), py::arg("width_cells"), py::arg("height_cells"),
          "The cell (x, y) holding a metric point by map_server's rule, or None outside the map.")
      .def("__repr__", [](const MapMetadata& md) {
        return "MapMetadata(format='" + md.format + "', metric=" + (md.metric ? "True" : "False") +
               ", resolution_m=" + std::to_string(md.resolution_m) + ", origin=(" +
               std::to_string(md.origin[0]) + ", " + std::to_string(md.origin[1]) + ", " +
               std::to_string(md.origin[2]) + "))";
      });

  py::class_<PyMap, std::shared_ptr<PyMap>>(
      m, "Map",
      "A map: cells (a NumPy array of cell-kind codes, shape (H, W) or (Z, Y, X): x fastest) and metadata.")
      .def(py::init([](const py::array& cells, const std::vector<int>& periodic) {
             auto p = std::make_shared<PyMap>();
             p->grid = grid_from_array(cells, periodic, "Map(cells)");
             p->meta.format = "array";
             return p;
           }),
           py::arg("cells"), py::arg("periodic") = std::vector<int>{},
           "A map from an int8 or uint8 array of cell-kind codes; `periodic` lists axes (x = 0) that wrap.")
      .def_property_readonly(
          "cells",
          [](py::object self) {
            const PyMap& mp = self.cast<const PyMap&>();
            const auto* data = reinterpret_cast<const std::uint8_t*>(mp.grid.cells().data());
            py::array_t<std::uint8_t> view(numpy_shape(mp.grid.shape()), data, self);
            // read-only: the codes are checked when a map is made (Map(cells.copy()) edits them)
            py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return view;
          },
          "The cell-kind codes, uint8, a read-only view (no copy) of shape (H, W) or (Z, Y, X).")
      .def_property_readonly(
          "shape", [](const PyMap& mp) { return py::tuple(py::cast(numpy_shape(mp.grid.shape()))); },
          "The NumPy shape: the extents reversed, (H, W) in 2-D.")
      .def_property_readonly(
          "extents", [](const PyMap& mp) { return mp.grid.shape().extents(); },
          "The extents x first: [W, H, ...].")
      .def_property_readonly("dims", [](const PyMap& mp) { return mp.grid.dims(); })
      .def_property_readonly(
          "periodic", [](const PyMap& mp) { return periodic_axes(mp.grid); }, "The axes that wrap (x = 0).")
      .def_property(
          "metadata", [](const PyMap& mp) { return mp.meta; },
          [](PyMap& mp, const MapMetadata& md) { mp.meta = md; },
          "The map's MapMetadata (a copy; assign to change it).")
      .def(
          "count",
          [](const PyMap& mp, int code) {
            const auto kind = cell_kind_from_code(static_cast<std::uint8_t>(code));
            if (code < 0 || !kind)
              throw InputError("count: " + std::to_string(code) + " is not a cell kind 0..4");
            return mp.grid.count(*kind);
          },
          py::arg("code"), "Cells of one kind.")
      .def(
          "to_occupancy",
          [](const PyMap& mp) {
            return owning_array(occupancy_from_grid(mp.grid), {static_cast<py::ssize_t>(mp.grid.size())});
          },
          "nav_msgs/OccupancyGrid data: int8, row-major, row 0 at the bottom, 100 obstacle, 0 free.")
      .def_static(
          "from_occupancy",
          [](const py::array_t<std::int8_t, py::array::c_style | py::array::forcecast>& data, Index width,
             Index height, std::optional<double> resolution_m, std::array<double, 3> origin,
             double occupied_thresh, double free_thresh, bool unknown_free) {
            OccupancyOptions o;
            o.occupied_thresh = occupied_thresh;
            o.free_thresh = free_thresh;
            o.unknown_free = unknown_free;
            auto p = std::make_shared<PyMap>();
            p->grid =
                grid_from_occupancy({data.data(), static_cast<std::size_t>(data.size())}, width, height, o);
            p->meta.format = "occupancy";
            p->meta.occupied_thresh = occupied_thresh;
            p->meta.free_thresh = free_thresh;
            if (resolution_m) {
              if (!(*resolution_m > 0.0))
                throw InputError("resolution_m: must be a positive number of metres");
              p->meta.metric = true;
              p->meta.resolution_m = *resolution_m;
              p->meta.origin = origin;
            }
            return p;
          },
          py::arg("data"), py::arg("width"), py::arg("height"), py::arg("resolution_m") = py::none(),
          py::arg("origin") = std::array<double, 3>{0, 0, 0}, py::arg("occupied_thresh") = 0.65,
          py::arg("free_thresh") = 0.196, py::arg("unknown_free") = false,
          "A map from nav_msgs/OccupancyGrid data (row 0 at the bottom) and its info's resolution and "
          "origin.")
      .def("__repr__", [](const PyMap& mp) {
        return "Map(" + mp.grid.shape().to_string() + ", format='" + mp.meta.format + "'" +
               (mp.meta.path.empty() ? "" : ", path='" + mp.meta.path + "'") + ")";
      });

  m.def(
      "load_map",
      [](const std::string& path, const std::vector<int>& periodic, bool invert, double threshold) {
        auto p = std::make_shared<PyMap>();
        MapLoadOptions lo;
        lo.periodic = periodic;
        lo.invert = invert;
        lo.threshold = threshold;
        without_gil([&] {
          p->grid = load_map(path, lo, &p->meta);
          return 0;
        });
        return p;
      },
      py::arg("path"), py::arg("periodic") = std::vector<int>{}, py::arg("invert") = false,
      py::arg("threshold") = 0.5,
      "Loads a map by its extension: .map, .yaml/.yml (ROS), .pgm, .png, .npy (docs/maps.md).");
  m.def(
      "save_map",
      [](const std::string& path, const PyMap& map) {
        without_gil([&] {
          // a metric map keeps its frame in a ROS YAML (save_map alone writes the default one)
          if (is_yaml(path) && map.meta.metric)
            write_ros_map(path, map.grid, map.meta);
          else
            save_map(path, map.grid);
          return 0;
        });
      },
      py::arg("path"), py::arg("map"),
      "Writes a map by its extension: .npy, .map, .pgm, .png, .yaml/.yml (with the map's resolution and "
      "origin).");
}

}  // namespace hfgrid::python
