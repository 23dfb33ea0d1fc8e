// A flight's forces, control inputs and trajectory over time as one PNG, the
// way the paper's Figures 7-9 show the head-on run (repulsive forces, roll /
// pitch / thrust inputs, the vehicle's position), for `pavtrainer fly --plot`.
#pragma once

#include <string>
#include <vector>

#include "recordings/session/session.hpp"
#include "trainer/render/charts/line_plot.hpp"

namespace pav::trainer {

/// Six panels over t [s], 1100 px wide, 140 px each (linePlotHeight(6, 140) high):
///  1. F_rep_B (eq 13, body FLU) x, y, z [field units], dashed +-F_max; y range +-1.1 max(F_max, min(max |F|,
///     3 F_max)) (F_max: the largest axis of converter.f_max), larger forces drawn clipped at the border;
///  2. roll and pitch [deg]: the assist's correction (solid) and the pilot's command (dashed); y range
///     +-1.1 max(5 deg, max |angle|);
///  3. thrust [N]: the assist's correction (solid), the pilot's command (dashed), dashed m g;
///  4. distance [m]: clearance (hull to obstacle surface) and nearest cloud point (vehicle centre), dashed
///  r_soi;
///  5. y and z of p_WB [m] (world ENU), dashed: the top of each static obstacle;
///  6. x of p_WB [m], dashed: the near and far faces of each static obstacle.
/// The session's events as labelled vertical lines across the panels (eventMarks; impacts red).
/// Throws std::runtime_error naming the path if it cannot be written.
void writeFlightPlot(const recordings::Session& session, const std::string& png_path);

/// The trajectory seen from above (x-y, side = false) or the side (x-z), axes in metres (world ENU), the path
/// coloured by time (colour bar t [s]), obstacle footprints (static ones at their place, moving ones at the
/// start) in grey, the start and each impact marked. About 900 px wide.
void writeTrajectoryFigure(const recordings::Session& session, const std::string& png_path, bool side);

/// Roll, pitch [deg] and thrust [N] over t: the pilot's command (dashed), the assist's correction and the
/// total the vehicle flew; the session's events as labelled vertical lines across the panels (impacts red).
void writeCommandsPlot(const recordings::Session& session, const std::string& png_path);

/// The series writeFlightPlot draws, for any renderer (`pavtrainer report` draws them as SVG): the six panels
/// above with their titles, series (label, colour, dashed), y labels; filled frame by frame with
/// appendFlightFrame (one value per series and frame), then fitFlightPanels sets the y ranges and guides.
std::vector<PlotPanel> flightPanels(const recordings::Scenario& scenario);
void appendFlightFrame(std::vector<PlotPanel>& panels, const recordings::Frame& frame);
void fitFlightPanels(std::vector<PlotPanel>& panels, const recordings::Scenario& scenario);
/// writeFlightPlot's title: scenario, sensor, assist and its mode, seed, pilot, and the what-if (the --set
/// overrides, open or closed loop) when there is one.
std::string flightTitle(const recordings::Session& session);
/// "assist off", "assist on (paper)", "assist on (improved)".
std::string assistText(const recordings::Scenario& scenario);
/// "what-if field.mu=10, ..." ("open-loop what-if ..." for replay --set); empty without overrides.
std::string whatIfText(const recordings::Session& session);
/// A red vertical line at each impact (collision and ground contact), labelled with its speed when labelled;
/// a burst of them shares one label ("4 impacts (0.4 s), up to 2.69 m/s", layoutEventLabels).
std::vector<PlotMark> impactMarks(const recordings::Session& session, bool labelled);

/// Every event as a vertical line (writeFlightPlot's and writeCommandsPlot's, across every panel): impacts as
/// impactMarks, the others in a colour per event type, labelled with the type when labelled.
std::vector<PlotMark> eventMarks(const recordings::Session& session, bool labelled);

/// The same for writeCommandsPlot's roll, pitch and thrust panels (pilot dashed, assist, total).
std::vector<PlotPanel> commandPanels();
void appendCommandFrame(std::vector<PlotPanel>& panels, const recordings::Frame& frame);
void fitCommandPanels(std::vector<PlotPanel>& panels, const recordings::Scenario& scenario);

/// Every figure of a session into a folder: trajectory-top.png, trajectory-side.png, flight.png (forces,
/// inputs, distances, position: writeFlightPlot), commands.png. Returns the files written.
std::vector<std::string> writeSessionFigures(const recordings::Session& session, const std::string& dir);

}  // namespace pav::trainer
