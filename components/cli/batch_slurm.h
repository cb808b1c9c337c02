#pragma once
// devre batch --slurm (batch_slurm.cc): a campaign as a Slurm job array and a merge job.

#include <filesystem>
#include <string>
#include <vector>

#include "campaign/campaign.h"

namespace devre::cli {

// Writes the campaign's job array and merge job into OUT/slurm/ and submits them with sbatch
// (`sbatch` options passed to both): task I runs the runs K with K mod `slices` = I into
// OUT/runs/K/; the merge job, after every task has ended whatever their verdicts, makes the
// summary. Prints the two job ids on stdout. Returns the exit code.
int submit_slurm(const campaign::Campaign& c, const std::filesystem::path& campaign_file,
                 const std::filesystem::path& out, const std::string& exe, int slices, long long runs, int domain,
                 const std::vector<std::string>& sbatch);

}  // namespace devre::cli
