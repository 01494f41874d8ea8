// app/battle_output.h — what `simulate` and `eval` write per battle, written in
// one place so both commands agree:
//  * `--record ARG`: ARG ending in ".skyrep" is a file (several episodes:
//    STEM_0000.skyrep, STEM_0001.skyrep, ...); anything else is a folder that
//    receives battle_0000.skyrep, battle_0001.skyrep, ... The number is the
//    0-based episode index printed beside each battle (its "episode" field).
//  * `--json OUT`: a path in both commands ("-" prints to stdout); the file is
//    written atomically once every battle has run.
//  * one JSON row per battle: episode, seeds, winner, end, length and both
//    sides' metrics (sim/world/metrics.h, paper 3.4).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "sim/world/episode.h"

namespace skyisle::app {

// sim::end_reason_name, but "running" for a battle that has not ended.
const char* battle_end_name(sim::EndReason r);   // "elimination" | "capture" | "time_limit" | "running"
const char* winner_name(int winner);             // "red" | "blue" | "draw"

// BASE with _NNNN (the 0-based episode) before its extension: out.mp4 -> out_0003.mp4.
std::string numbered_path(const std::string& base, int episode);
// Replay file of episode `episode` (0-based) of `episodes` for a --record argument.
std::string record_path(const std::string& arg, int episode, int episodes);
// Creates the folder a --record argument needs (its parent, or itself). Throws CliError.
void prepare_record(const std::string& arg);

nlohmann::ordered_json metrics_json(const sim::EpisodeMetrics& m);
nlohmann::ordered_json episode_json(int episode, const sim::EpisodeResult& r, const std::string& record);

// Writes `j` (indent 2) to `out` atomically, or to stdout when out is "-". Throws CliError.
void write_json_output(const std::string& out, const nlohmann::ordered_json& j, const char* option = "--json");

}  // namespace skyisle::app
