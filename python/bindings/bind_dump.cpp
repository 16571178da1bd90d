// LAMMPS dump trajectories read frame by frame (io::DumpFile): an iterator of Packings that
// reads one frame per step, never the whole file.
#include <cstdint>
#include <memory>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "granmod/io/lammps_dump_read.hpp"

namespace granmod::python {

namespace {

struct DumpFrames {
  std::unique_ptr<io::DumpFile> file;
  std::optional<std::int64_t> timestep;  // of the frame last returned
};

}  // namespace

void bind_dump(py::module_& m) {
  py::class_<DumpFrames>(m, "DumpFrames",
                         "The frames of a LAMMPS dump as Packings, read one at a time.")
      .def("__iter__", [](DumpFrames& d) -> DumpFrames& { return d; })
      .def("__next__",
           [](DumpFrames& d) {
             std::optional<io::DumpFrame> f;
             {
               py::gil_scoped_release release;
               f = d.file->next();
             }
             if (!f) throw py::stop_iteration();
             d.timestep = f->step;
             return std::make_shared<io::PackingData>(std::move(f->data));
           })
      .def_property_readonly(
          "timestep", [](const DumpFrames& d) { return d.timestep; },
          "TIMESTEP of the frame last returned (None before the first).");
  m.def(
      "read_dump_frames",
      [](const std::filesystem::path& path) {
        DumpFrames d;
        d.file = std::make_unique<io::DumpFile>(path);
        return d;
      },
      py::arg("path"),
      R"doc(Iterate over the frames of a LAMMPS dump (`dump custom`, as LAMMPS or `granmod run
--trajectory` write it), yielding one Packing per frame; the file is read frame by frame. A
malformed frame raises InputError when it is reached.)doc");
}

}  // namespace granmod::python
