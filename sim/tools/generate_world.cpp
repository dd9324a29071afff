// ctxsar_generate_world: writes a seeded world and its a priori map into a folder (docs/worlds.md),
// reads them back with the loaders, prints what it made and optionally renders a PNG picture.
#include <cairo.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctxsar/core/error.hpp>
#include <ctxsar/sim/world.hpp>
#include <ctxsar/sim/world_generator.hpp>
#include <ctxsar/world/apriori_map.hpp>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

namespace {

using ctxsar::sim::World;
using ctxsar::sim::WorldGenerator;

/// One pixel per walls cell: walls black, floor white shaded brown by roughness and blue by
/// height, holes red; then victims, radio stations (with their range), events and the start.
void render(const World& w, const std::filesystem::path& png) {
  const auto& g = w.geometry();
  const auto& tr = w.terrain();
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, g.width, g.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int row = 0; row < g.height; ++row) {
    const int iy = g.height - 1 - row;
    auto* px = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(row) * stride);
    for (int ix = 0; ix < g.width; ++ix) {
      const ctxsar::world::Cell c{ix, iy};
      double r = 1.0, gr = 1.0, b = 1.0;
      if (w.isWall(c)) {
        r = gr = b = 0.0;
      } else if (w.isOutside(c)) {
        r = gr = b = 0.5;
      } else if (tr.holes && tr.holes->at(c) < ctxsar::sim::Terrain::kHoleBelow) {
        r = 0.85, gr = 0.0, b = 0.0;
      } else {
        const double rough = tr.roughness ? tr.roughness->at(c) / 255.0 : 0.0;
        const double h = tr.height ? std::min(1.0, tr.height->at(c) * tr.height_scale_m) : 0.0;
        r = 1.0 - rough * 0.45 - h * 0.75;
        gr = 1.0 - rough * 0.6 - h * 0.55;
        b = 1.0 - rough * 0.85 - h * 0.05;
      }
      auto byte = [](double v) {
        return static_cast<std::uint32_t>(std::clamp(v, 0.0, 1.0) * 255);
      };
      px[ix] = (byte(r) << 16) | (byte(gr) << 8) | byte(b);
    }
  }
  cairo_surface_mark_dirty(surface);
  cairo_t* cr = cairo_create(surface);
  // World metres to pixels: y up the picture.
  const double s = 1.0 / g.resolution_m;
  auto X = [&](double x) { return (x - g.origin_x_m) * s; };
  auto Y = [&](double y) { return g.height - (y - g.origin_y_m) * s; };
  for (const auto& st : w.commStations()) {
    cairo_set_source_rgba(cr, 0.0, 0.6, 0.0, 0.8);
    cairo_set_line_width(cr, 2.0);
    const double dash[] = {8.0, 6.0};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_arc(cr, X(st.x_m), Y(st.y_m), st.range_m * s, 0, 2 * M_PI);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_rectangle(cr, X(st.x_m) - 7, Y(st.y_m) - 7, 14, 14);
    cairo_fill(cr);
  }
  for (const auto& e : w.events()) {
    cairo_set_source_rgb(cr, 0.9, 0.0, 0.9);
    cairo_set_line_width(cr, std::max(4.0, e.width_m * s));
    cairo_move_to(cr, X(e.x0_m), Y(e.y0_m));
    cairo_line_to(cr, X(e.x1_m), Y(e.y1_m));
    cairo_stroke(cr);
  }
  for (const auto& v : w.victims()) {
    cairo_arc(cr, X(v.x_m), Y(v.y_m), 7.0, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, 1.0, 0.55, 0.0);
    if (v.occlusion > 0.5) {  // occluded: a ring
      cairo_set_line_width(cr, 3.0);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
    if (v.z_m > 0.5) {  // elevated: a second, outer ring
      cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
      cairo_set_line_width(cr, 2.0);
      cairo_arc(cr, X(v.x_m), Y(v.y_m), 11.0, 0, 2 * M_PI);
      cairo_stroke(cr);
    }
  }
  const auto& st = w.start();
  cairo_set_source_rgb(cr, 0.0, 0.2, 1.0);
  cairo_move_to(cr, X(st.x_m) + 14 * std::cos(st.yaw_rad), Y(st.y_m) - 14 * std::sin(st.yaw_rad));
  cairo_line_to(cr, X(st.x_m) + 9 * std::cos(st.yaw_rad + 2.4),
                Y(st.y_m) - 9 * std::sin(st.yaw_rad + 2.4));
  cairo_line_to(cr, X(st.x_m) + 9 * std::cos(st.yaw_rad - 2.4),
                Y(st.y_m) - 9 * std::sin(st.yaw_rad - 2.4));
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, png.string().c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw ctxsar::RuntimeError("cannot write '" + png.string() +
                               "': " + cairo_status_to_string(status));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes a seeded ctxsar world (world.yaml + a priori map) into a folder."};
  ctxsar::sim::WorldGeneratorOptions o;
  std::string out, png;
  app.add_option("--seed", o.seed, "seed of the generator (std::mt19937_64)")
      ->capture_default_str();
  app.add_option("--out", out, "folder to write into (created)")->required();
  app.add_option("--size-m", o.size_m, "side of the square arena, metres")->capture_default_str();
  app.add_option("--resolution-m", o.resolution_m, "walls/terrain cell size, metres")
      ->capture_default_str();
  app.add_option("--flip-fraction", o.apriori_flip_fraction,
                 "fraction of a priori zones set to a wrong level")
      ->capture_default_str();
  app.add_option("--description", o.description, "free text for world.yaml")->capture_default_str();
  app.add_option("--png", png, "also render a picture of the world to this PNG file");
  CLI11_PARSE(app, argc, argv);
  try {
    const WorldGenerator generator(o);
    const ctxsar::sim::GeneratedWorld generated = generator.generate();
    WorldGenerator::write(generated, out);
    // Read back what was written, as the simulator and the robot will.
    const World w = World::load(std::filesystem::path(out) / "world.yaml");
    const auto apriori = ctxsar::world::AprioriMap::load(w.aprioriPath());
    int occluded = 0, elevated = 0;
    for (const auto& v : w.victims()) {
      occluded += v.occlusion > 0.5;
      elevated += v.z_m > 0.5;
    }
    int known = 0, agree = 0;
    const double block = o.apriori_block_m;
    for (double y = 0; y + block <= o.size_m + 1e-9; y += block)
      for (double x = 0; x + block <= o.size_m + 1e-9; x += block) {
        const auto truth = WorldGenerator::trueMobility(w, x, y, block);
        if (truth == ctxsar::world::Mobility::Unknown) continue;
        ++known;
        agree += apriori.mobilityAt(x + block / 2, y + block / 2) == truth;
      }
    std::printf(
        "wrote %s: %d x %d cells of %.2f m, reachable %.0f m2, %zu victims (%d occluded, "
        "%d elevated), %zu comm stations, %zu events, a priori mobility agrees on "
        "%d / %d zones (%.1f%%)\n",
        out.c_str(), w.geometry().width, w.geometry().height, w.geometry().resolution_m,
        WorldGenerator::reachableArea_m2(w), w.victims().size(), occluded, elevated,
        w.commStations().size(), w.events().size(), agree, known,
        known ? 100.0 * agree / known : 0.0);
    if (!png.empty()) render(w, png);
  } catch (const ctxsar::InputError& e) {
    std::cerr << "ctxsar_generate_world: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ctxsar_generate_world: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
