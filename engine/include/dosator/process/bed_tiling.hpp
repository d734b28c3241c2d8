// Tiling a bed: nx x ny copies of a settled bed side by side are a settled bed of an nx times ny larger
// box. The bed is periodic in x and y, so a copy's particles meet the next copy's exactly as they meet
// their own images: every contact, its overlap and its history (the Luding delta_max of the settling, the
// tangential springs, the floor contacts) are those of the bed, and the larger bed is at rest as the bed
// was. What it lacks is structure on scales above the bed's box (it repeats with the bed's period), which a
// granular packing, correlated over a few particle diameters, does not have. The use: beds for large boxes
// (the box-size checks of tall beds, validation/sensitivity/README.md) without settling them, which costs
// about as much as the dose (the suite's 8 mm bed of h = 10 mm, 175,000 particles inserted: 73 min).
#pragma once
#include "dosator/process/bed_file.hpp"

#include <string>

namespace dosator {

// The bed of nx x ny copies of `bed` (copy (tx, ty) shifted by (tx box_x, ty box_y)): particles with new
// ids (copy t = tx + nx ty holds id + t x bed's next_id), the pair list rebuilt for the larger box with
// every pair's history carried from the bed, the floor's histories copied, time and step count kept. Its
// attributes are the bed's with box_x, box_y multiplied and `tiled_from` (source, the file the caller
// names), `tiles_x`, `tiles_y` (the copies of the settled bed: a tiled bed's own tiles times nx, ny) added; the configuration text gets a comment line saying so (its [box]
// is the source's). InputError unless 1 <= nx, ny <= 64 and the result has fewer than 2^32 particles.
BedFile tile_bed(const BedFile& bed, int nx, int ny, const std::string& source);

} // namespace dosator
