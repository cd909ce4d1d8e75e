#pragma once
// `shearcell export DIR --vtk OUTDIR [--every K]`: frames as VTK XML PolyData (one .vtp per
// frame, base64 binary data arrays) and a .pvd series with the times, for ParaView (set
// the glyphs' scale to the `radius` array).
#include <string>

namespace shearcell {

struct ExportOptions {
  std::string dir, out_dir;
  int every = 1;
};

int run_export_vtk(const ExportOptions& options);

}  // namespace shearcell
