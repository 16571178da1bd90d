#pragma once
// VTK XML PolyData (.vtp) written by hand (ascii Float64/Int64; ParaView, OVITO and PyVista read
// it). Layout (docs/formats.md):
//  - particles: one vertex per particle at its centre wrapped into the cell (z = 0); point data
//    `radius`, `id` and the caller's per-particle columns;
//  - contacts: the wrapped particle centres plus one ghost point x_p + l for every contact whose
//    branch vector leaves the cell, and one line per contact from p to q (or to q's ghost), so no
//    line ever crosses the box and every line has the contact's length |l|; point data `radius`,
//    `id`, `ghost`; cell data the caller's per-contact columns;
//  - cell: the parallelogram h [0,1]^2 as one polygon.
// An optional note (provenance) goes into an XML comment after the declaration (a "--", which an
// XML comment cannot hold, is written "- -"; invalid UTF-8 and control characters '?').
#include <filesystem>
#include <string>
#include <vector>

#include "granmod/io/column.hpp"
#include "granmod/packing/contact_network.hpp"

namespace granmod::io {

void write_particles_vtp(const std::filesystem::path& path, const packing::Packing& packing,
                         const std::vector<Column>& point_data = {}, const std::string& note = {});

void write_contacts_vtp(const std::filesystem::path& path, const packing::Packing& packing,
                        const packing::ContactNetwork& net,
                        const std::vector<Column>& cell_data = {}, const std::string& note = {});

void write_cell_vtp(const std::filesystem::path& path, const core::Cell& cell,
                    const std::string& note = {});

/// The XML comment a note becomes ("" for no note): "<!-- note -->\n", every "--" of the note
/// written "- -", every invalid UTF-8 byte and control character but tab and newline '?'.
std::string xml_comment(const std::string& note);

}  // namespace granmod::io
