#pragma once
// Zemax OpticStudio sequential lens files (.zmx) read into a Prescription.
//
// Read: UTF-8/ASCII or UTF-16 (text_encoding.h), CRLF or LF. Global records UNIT (MM, CM, IN,
// METER), NAME, MODE (SEQ only), ENPD / FNUM / FLOA (the aperture), WAVM / WAVL (µm), FTYP (its 1st
// number: the field type, 0 = angles; its 3rd and 4th: how many fields and wavelengths are in use),
// XFLN / YFLN (angle fields: the largest becomes max_field_angle_rad), PWAV (the primary). Surface records (indented, after
// SURF n): TYPE (STANDARD, the default when absent, or EVENASPH), CURV, CONI, DISZ (INFINITY on the
// object surface only), GLAS (a catalogue name, MIRROR, or — solve type 1 — a model glass from the
// inline n_d and V_d), DIAM (semi-diameter), CLAP / FLAP (a circular aperture: its radius becomes
// the semi-diameter), STOP, PARM (EVENASPH: the r², r⁴ … r¹⁶ terms; STANDARD: must be 0), XDAT (must be 0).
// Pickups and solves (CURV/GLAS/DIAM pickup fields, PZUP, MAZH) are read as the resolved values
// the file writes on the line.
// Skipped as cosmetic: COMM, HIDE, MIRR (the mirror substrate drawn in layouts, not a mirror),
// SLAB, POPS, COAT (a coating of the program's coating file: the surface stays uncoated Fresnel
// here), FIMP, MEMA, OEMA, TCE, and every other global record (fields, tolerances, merit function).
// Refused with FILE:LINE: other surface types (COORDBRK, TOROIDAL, …), unknown surface records
// (decenters, tilts, obscurations, …), a finite object distance, a curved image surface, glass in
// object space, annular apertures, non-sequential files, OBNA apertures.
// The OBJ surface is dropped and the IMA surface becomes the image plane: a file with N SURF
// blocks gives N − 2 surfaces.
#include <filesystem>
#include <string>
#include <string_view>

#include "optics/glass_catalog.h"
#include "optics/prescription.h"

namespace stray::optics {

Prescription read_zemax(const std::filesystem::path& file, const GlassCatalog& catalog = GlassCatalog::standard());

// The same from the file's raw bytes; `file` names it in messages.
Prescription parse_zemax(std::string_view bytes, const std::string& file,
                         const GlassCatalog& catalog = GlassCatalog::standard());

}  // namespace stray::optics
