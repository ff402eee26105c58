// The viewer's scripted mode: a file of events (orbit, set a parameter, wait, screenshot, ...) run as if a user did them.
#pragma once
#include <string>
#include <vector>

namespace pv {

// One line of a script. Lines (# starts a comment):
//   orbit AZIMUTH [ELEVATION [FRAMES]]   degrees about the focal point, spread over FRAMES interaction frames (1)
//   zoom FACTOR [FRAMES]                 dolly toward the focal point (> 1 zooms in)
//   pan RIGHT UP [FRAMES]                move the view's content by fractions of the window height
//   set FLAG [VALUE...] ...              render flags as `pvcast render` takes them: set --min-swirl 0.5 --dvr on
//   view far|close-up|reset              the benches' far view and close-up; the first frame's camera
//   wait                                 until the frame converges
//   frames N                             show N more frames before going on
//   screenshot FILE.png                  the converged frame (waits for it), as `pvcast render` would write it
//   capture FILE.png                     the window as shown now, panels included
//   save-camera FILE.pvcc / load-camera FILE.pvcc
//   print-command FILE                   the `pvcast render` command of the current frame (its -o is FILE.png)
//   panel on|off, help on|off            what the window shows beside the frame
//   time T                               a time series' step stored nearest to T (an error outside its range)
//   play N                               play N steps on, each shown converged (wrapping at the end)
//   quit
struct ScriptStep {
    enum Kind { Orbit, Zoom, Pan, Set, View, Wait, Frames, Screenshot, Capture, SaveCamera, LoadCamera, PrintCommand, Panel, Help,
                Time, Play, Quit };
    Kind kind;
    std::vector<std::string> args;  // the words after the command
    double a = 0, b = 0;            // orbit: azimuth, elevation; zoom: factor; pan: right, up; time: T
    int frames = 1;                 // interaction frames an orbit, zoom or pan is spread over; play: steps
    int line = 0;
    std::string word;               // the event as the script spells it ("screenshot"), for messages
    // Whether the step writes the file it names (screenshot, capture, save-camera, print-command).
    bool writes() const;
};

// Reads and checks a whole script up front, so a typo fails before the window opens. Throws pv::Error
// "FILE:LINE: what is wrong". The file is read under the input policy (core/files.h readInputFile): a regular
// file of at most 16 MiB, lines of at most 4096 bytes; motions are bounded (|angle|, |pan| <= 1e6, zoom factors
// within 1e-6..1e6), so no step can carry the camera beyond finite numbers.
std::vector<ScriptStep> readScript(const std::string& path);
// The same from the script's text, `path` naming it in messages (the fuzzer's entry).
std::vector<ScriptStep> parseScript(const std::string& text, const std::string& path);

}  // namespace pv
