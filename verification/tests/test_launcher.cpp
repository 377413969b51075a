// The campaign's launcher templates (`perisif campaign --launcher`): which templates are refused,
// and the command line a run's command becomes under one (run by /bin/sh, so every word that
// came from the run is shell-quoted).
#include <string>

#include <gtest/gtest.h>

#include "verification/cases/campaign.hpp"

namespace perisif::verification {
namespace {

LaunchedRun pd_run() {
    LaunchedRun r;
    r.command = {"/opt/perisif", "run", "/s/edge crack.toml", "--set", "load[0].value=it's"};
    r.ranks = 1;
    r.threads = 4;
    r.name = "ec_dx2mm_m3";
    r.dir = "/c/runs/ec_dx2mm_m3";
    return r;
}

TEST(Launcher, SlurmTemplateQuotesEveryWordOfTheCommand) {
    EXPECT_EQ(expand_launcher("srun -n {ranks} -c {threads} --job-name {name} {command}", pd_run()),
              "srun -n 1 -c 4 --job-name 'ec_dx2mm_m3' '/opt/perisif' 'run' '/s/edge crack.toml' "
              "'--set' 'load[0].value=it'\\''s'");
}

TEST(Launcher, DirAndRepeatedPlaceholders) {
    EXPECT_EQ(expand_launcher("cd {dir}/.. && {command} # {name} {name}", pd_run()).substr(0, 30),
              "cd '/c/runs/ec_dx2mm_m3'/.. &&");
    EXPECT_NE(expand_launcher("{command} # {name} {name}", pd_run()).find("'ec_dx2mm_m3' 'ec_dx2mm_m3'"),
              std::string::npos);
}

TEST(Launcher, ShellVariablesAndOtherBracesAreLeftAlone) {
    EXPECT_EQ(launcher_problem("env X=${SLURM_JOB_ID} {command} {1} {A}"), "");
    EXPECT_EQ(expand_launcher("env X=${SLURM_JOB_ID} {command}", pd_run()).substr(0, 25),
              "env X=${SLURM_JOB_ID} '/o");
}

TEST(Launcher, TemplateWithoutCommandIsRefused) {
    const std::string why = launcher_problem("srun -n {ranks}");
    EXPECT_NE(why.find("{command}"), std::string::npos) << why;
    EXPECT_THROW(expand_launcher("srun -n {ranks}", pd_run()), std::invalid_argument);
    EXPECT_NE(launcher_problem(""), "");
}

TEST(Launcher, UnknownPlaceholderIsRefused) {
    const std::string why = launcher_problem("srun -c {thread} {command}");
    EXPECT_NE(why.find("{thread}"), std::string::npos) << why;
}

} // namespace
} // namespace perisif::verification
