// The XDMF sidecar lets ParaView open a trajectory: one Polyvertex grid per
// frame, each array a slab of one frame of the H5MD value dataset.
//
// The slab is written in XDMF 3's own HDF syntax, "file:dataset|start:
// stride:count:dataspace" inside one DataItem. ParaView 5.11's default
// reader (Xdmf3ReaderS) crashes on ItemType="HyperSlab" geometry and skips
// HyperSlab attributes; it reads this form frame by frame
// (scripts/check-paraview).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "files/write_failure.h"
#include "traj/layout.h"
#include "traj/reader.h"
#include "traj/writer.h"

namespace shakebox::traj {

namespace {

// Text as XML character data: a file may be named 'a&b<c>"d.h5'.
std::string xmlEscaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string number(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// A value of the whole frame (VTK field data), e.g. the box's velocity.
std::string frameValue(const char* name, std::span<const double> values, std::size_t frame) {
  if (frame >= values.size()) return {};
  return std::string("<Attribute Name=\"") + name +
         "\" AttributeType=\"Scalar\" Center=\"Grid\">\n<DataItem Dimensions=\"1\" "
         "NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" +
         number(values[frame]) + "</DataItem>\n</Attribute>\n";
}

// One frame of /particles/all/<name>/value, `components` values a particle.
std::string frameSlab(const std::string& h5_name, const char* name, std::size_t frame,
                      std::size_t frames, std::size_t particles, int components,
                      const char* number_type, int precision) {
  const std::string n = std::to_string(particles), k = std::to_string(frame),
                    total = std::to_string(frames);
  const bool vector = components > 1;
  const std::string dims = vector ? n + " " + std::to_string(components) : n;
  std::string text = "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + number_type +
                     "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" +
                     h5_name + ":/particles/all/" + name + "/value|";
  text += vector ? k + " 0 0:1 1 1:1 " + dims + ":" + total + " " + dims
                 : k + " 0:1 1:1 " + dims + ":" + total + " " + dims;
  return text + "</DataItem>\n";
}

std::string attribute(const char* name, const char* type, const std::string& item) {
  return std::string("<Attribute Name=\"") + name + "\" AttributeType=\"" + type +
         "\" Center=\"Node\">\n" + item + "</Attribute>\n";
}

std::string staticItem(const std::string& h5_name, const char* name, std::size_t particles,
                       const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + std::to_string(particles) + "\" NumberType=\"" + number_type +
         "\" Precision=\"" + std::to_string(precision) + "\" Format=\"HDF\">" + h5_name +
         ":/particles/all/" + name + "</DataItem>\n";
}

}  // namespace

std::string sidecarPath(const std::string& h5_path) {
  std::filesystem::path xmf(h5_path);
  xmf.replace_extension(".xmf");
  return xmf.string();
}

void writeXdmfSidecar(const std::string& h5_path, const XdmfFrames& frames) {
  const std::filesystem::path xmf(sidecarPath(h5_path));
  const std::string h5_name = xmlEscaped(std::filesystem::path(h5_path).filename().string());
  const std::size_t particles = frames.particles, count = frames.time_s.size();
  // Written next to the file and renamed, so that a reader never sees half of it.
  const std::filesystem::path tmp = xmf.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw WriteError(files::failedWrite(xmf.string(), "cannot write the XDMF sidecar"));
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
        << "<Grid Name=\"trajectory\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string radius =
        attribute("radius_cm", "Scalar", staticItem(h5_name, "radius", particles, "Float", 8));
    const std::string species =
        attribute("species", "Scalar", staticItem(h5_name, "species", particles, "Int", 4));
    for (std::size_t k = 0; k < count; ++k) {
      auto slab = [&](const char* name, int components) {
        return frameSlab(h5_name, name, k, count, particles, components, "Float", 8);
      };
      out << "<Grid Name=\"frame" << k << "\" GridType=\"Uniform\">\n"
          << "<Time Value=\"" << number(frames.time_s[k]) << "\"/>\n"
          << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << particles << "\"/>\n"
          << "<Geometry GeometryType=\"XY\">\n"
          << slab("position", 2) << "</Geometry>\n"
          << attribute("velocity_cm_per_s", "Vector", slab("velocity", 2))
          << attribute("omega_rad_per_s", "Scalar", slab("omega", 1))
          << attribute("angle_rad", "Scalar", slab("angle", 1));
      if (frames.forces) out << attribute("force_dyn", "Vector", slab("force", 2));
      out << radius << species << frameValue("box_offset_cm", frames.box_offset_cm, k)
          << frameValue("box_velocity_cm_per_s", frames.box_velocity_cm_per_s, k) << "</Grid>\n";
    }
    out << "</Grid>\n</Domain>\n</Xdmf>\n";
    out.close();  // what is still buffered is written here, and may fail
    if (!out) {
      const std::string failed = files::failedWrite(xmf.string(), "cannot write the XDMF sidecar");
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw WriteError(failed);
    }
  }
  std::filesystem::rename(tmp, xmf);
}

void writeXdmfSidecar(const std::string& h5_path, std::size_t particles, std::size_t frames,
                      std::span<const double> frame_times_s) {
  XdmfFrames f;
  f.particles = particles;
  f.time_s = frame_times_s.first(std::min(frames, frame_times_s.size()));
  writeXdmfSidecar(h5_path, f);
}

void writeXdmfSidecarOf(const std::string& h5_path) {
  const Reader in(h5_path);
  const Series offset = in.observable(path::kBoxOffset);
  const Series velocity = in.observable(path::kBoxVelocity);
  XdmfFrames f;
  f.particles = in.particleCount();
  f.time_s = std::span<const double>(in.frameTime_s()).first(in.frameCount());
  if (offset.size() >= in.frameCount() && velocity.size() >= in.frameCount()) {
    f.box_offset_cm = offset.value;
    f.box_velocity_cm_per_s = velocity.value;
  }
  f.forces = in.has(std::string(path::kForce) + "/value");
  writeXdmfSidecar(h5_path, f);
}

}  // namespace shakebox::traj
