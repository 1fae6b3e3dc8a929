/* Multi-sensor place recognition (placerec). */
#pragma once

#include <set>
#include <string>

namespace placerec
{
/** A run's output folder written as one: every output goes first to a
 * staging folder inside it (`DIR/.placerec-staging-PID`), and commit()
 * renames them all onto their final names and removes the earlier run's
 * files this run does not write. A run that fails before commit() (an
 * exception, a full disk) leaves the folder exactly as the earlier run left
 * it, rather than some of this run's files beside the rest of that one's.
 *
 * Destroyed uncommitted, it removes its staging folder. A staging folder a
 * killed run left behind is removed by the next run into the folder (its
 * process is gone). */
class StagedFolder
{
   public:
	/** Creates `dir` and its staging folder; throws std::runtime_error
	 * naming `dir` when either cannot be created or written, before any
	 * work is done. */
	explicit StagedFolder(std::string dir);
	~StagedFolder();
	StagedFolder(const StagedFolder&) = delete;
	StagedFolder& operator=(const StagedFolder&) = delete;

	/** Where an output called `name` (a plain file name) is written. */
	std::string file(const std::string& name) const;
	/** `name` in the folder is an earlier run's output that this run does
	 * not write: commit() removes it unless this run staged it after all. */
	void removeOnCommit(const std::string& name);
	/** Moves every staged file into the folder, removes the files marked
	 * stale, then the staging folder. Throws std::runtime_error naming the
	 * file when a rename fails. */
	void commit();

	const std::string& dir() const { return m_dir; }
	const std::string& stagingDir() const { return m_staging; }

   private:
	std::string m_dir, m_staging;
	std::set<std::string> m_stale;
	bool m_committed = false;
};

/** `text` with every staging folder's part of a path taken out
 * (`DIR/.placerec-staging-PID/x` becomes `DIR/x`): an error met while
 * writing an output names the file the user will look for. */
std::string withoutStagingFolder(std::string text);

}  // namespace placerec
