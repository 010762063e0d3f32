// The XDMF sidecar lets ParaView open a trajectory: one Polyvertex grid per
// frame whose geometry is a hyperslab of /particles/all/position/value.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "traj/writer.h"

namespace shakebox::traj {

void writeXdmfSidecar(const std::string& h5_path, std::size_t particles, std::size_t frames,
                      std::span<const double> frame_times_s) {
  std::filesystem::path xmf(h5_path);
  xmf.replace_extension(".xmf");
  const std::string h5_name = std::filesystem::path(h5_path).filename().string();
  // Written next to the file and renamed, so that a reader never sees half of it.
  const std::filesystem::path tmp = xmf.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw Error(xmf.string() + ": cannot write the XDMF sidecar");
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
        << "<Grid Name=\"trajectory\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < frames; ++k) {
      const double t = k < frame_times_s.size() ? frame_times_s[k] : 0.0;
      char time_text[64];
      std::snprintf(time_text, sizeof time_text, "%.17g", t);
      out << "<Grid Name=\"frame" << k << "\" GridType=\"Uniform\">\n"
          << "<Time Value=\"" << time_text << "\"/>\n"
          << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << particles << "\"/>\n"
          << "<Geometry GeometryType=\"XY\">\n"
          << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << particles << " 2\">\n"
          << "<DataItem Dimensions=\"3 3\" Format=\"XML\">" << k << " 0 0 1 1 1 1 " << particles
          << " 2</DataItem>\n"
          << "<DataItem Dimensions=\"" << frames << " " << particles
          << " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name
          << ":/particles/all/position/value</DataItem>\n"
          << "</DataItem>\n</Geometry>\n"
          << "<Attribute Name=\"radius_cm\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "<DataItem Dimensions=\"" << particles
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5_name
          << ":/particles/all/radius</DataItem>\n</Attribute>\n"
          << "<Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "<DataItem Dimensions=\"" << particles
          << "\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">" << h5_name
          << ":/particles/all/species</DataItem>\n</Attribute>\n"
          << "</Grid>\n";
    }
    out << "</Grid>\n</Domain>\n</Xdmf>\n";
    if (!out) throw Error(xmf.string() + ": cannot write the XDMF sidecar");
  }
  std::filesystem::rename(tmp, xmf);
}

}  // namespace shakebox::traj
