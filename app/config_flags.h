// app/config_flags.h — command-line flags that are training config keys
// (`train --episodes`, `bench train --batch`, ...). Each row sets its key
// through the config's key table (rl::set_value), so a flag and `--set KEY=V`
// are one thing: the same parsing, the same range checks (validate_config), the
// same name in messages (docs/train-config-reference.md).
#pragma once
#include <CLI/CLI.hpp>

#include <span>
#include <string>
#include <vector>

#include "rl/train_config.h"

namespace skyisle::app {

struct ConfigFlag {
  const char* flag;   // "--max-steps"
  const char* key;    // "max_steps"
  const char* value;  // what --help shows after the flag: "T"
  const char* help;
};

class ConfigFlags {
 public:
  // Adds one option per row to `cmd`; the object must outlive the parse.
  ConfigFlags(CLI::App& cmd, std::span<const ConfigFlag> rows)
      : rows_(rows.begin(), rows.end()), values_(rows.size()), options_(rows.size()) {
    for (size_t i = 0; i < rows_.size(); ++i)
      options_[i] = cmd.add_option(rows_[i].flag, values_[i], rows_[i].help)->type_name(rows_[i].value);
  }
  ConfigFlags(const ConfigFlags&) = delete;
  ConfigFlags& operator=(const ConfigFlags&) = delete;

  // The text given for `key`'s flag, or nullptr when it was not given.
  const std::string* given(const char* key) const {
    for (size_t i = 0; i < rows_.size(); ++i)
      if (std::string(rows_[i].key) == key && options_[i]->count()) return &values_[i];
    return nullptr;
  }

  // Sets the key of every flag given on `cfg` (throws rl::ConfigError naming the
  // flag and the key); appends those keys to `keys` when it is not null.
  void apply(rl::TrainConfig& cfg, std::vector<std::string>* keys = nullptr) const {
    for (size_t i = 0; i < rows_.size(); ++i)
      if (options_[i]->count()) {
        try {
          rl::set_value(cfg, rows_[i].key, values_[i]);
        } catch (const rl::ConfigError& e) {
          throw rl::ConfigError(std::string(rows_[i].flag) + ": " + e.what());
        }
        if (keys) keys->emplace_back(rows_[i].key);
      }
  }

 private:
  std::vector<ConfigFlag> rows_;
  std::vector<std::string> values_;  // sized once: CLI11 holds their addresses
  std::vector<CLI::Option*> options_;
};

}  // namespace skyisle::app
