// A study's results folder (docs/studies.md): made once for one study (study.json) and refused to another;
// its cells' results found, checked and, when damaged, set aside; its index opened, or set aside when it
// cannot be used.
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "trainer/study/batch.hpp"
#include "trainer/study/index.hpp"

namespace pav::study {

/// Makes dir a results folder of this study, or checks that it is one: another study's folder, or a folder
/// that is not a results folder, is refused (ConfigError) before anything is written.
void prepareFolder(const BatchStudy& b, const std::string& dir);

enum class Existing { kNone, kSame, kDamaged };

/// Whether the cell's result (rel, in dir) exists for this configuration; another configuration's is refused
/// (ConfigError, exit 2). A result of this configuration that does not read as a complete one (a torn copy, a
/// disk error) is kDamaged, why in *damage: the cell is flown again, never taken as done.
Existing existingResult(const std::string& dir, const std::string& rel, const std::string& config_hash,
                        StudyKind kind, std::string* damage = nullptr);

/// A damaged result is kept for whoever wants to look at it (REL.damaged, .damaged.1, ...): the cell is
/// deterministic and flies again into REL.
void setDamagedAside(const std::string& dir, const std::string& rel, const std::string& why);

/// What a stopped cell leaves: its journal and the temporary file of its session (REL.tmp.PID).
void removeLeftovers(const std::string& dir, const std::string& rel, pid_t pid);

/// The study index of dir; one that cannot be opened (not a database, damaged, another layout, a read-only
/// folder) is ConfigError (exit 2) with what to do, before the cell writes anything. verify: SQLite's
/// quick_check too (it reads the whole file).
std::unique_ptr<StudyIndex> openIndex(const BatchStudy& b, const std::string& dir, bool verify = false);

/// DIR/study.sqlite (with its -wal and -shm) renamed to study.sqlite.damaged (.damaged.1, ...); the name.
std::string setIndexAside(const std::string& dir);

/// The current time, UTC, ISO 8601 (the index's started and finished times).
std::string wallUtc();

}  // namespace pav::study
