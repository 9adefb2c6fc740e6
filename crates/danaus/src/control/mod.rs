//! Free flight on scenarios (crate danaus-control): a scenario resolves to the insect and
//! the kinematics, which become the plant of the free model (63) or (62); it is trimmed,
//! linearised, given an LQR and flown closed loop. Library functions return data; the
//! command line (`danaus trim`, `danaus fly`, `danaus fly-merge`) writes the files.
//!
//! - [`trim`](mod@trim): [`TrimRequest`], [`trim_scenario`] -> [`Trimmed`] (the trim, its
//!   `trim.json` report, the trimmed kinematics and a scenario that flies it open loop).
//! - [`perturb`]: [`Perturbation`] (`--perturb vx=0.1,pitch=2`) and [`Gust`]
//!   (`--gust step:x:0.05@0.5`), parsed with typed errors naming the key.
//! - [`fly`](mod@fly): [`FlyRequest`], [`fly_trimmed`] -> [`Flight`] (per-wingbeat log,
//!   samples for `trajectory.csv` / `trajectory.mcap`, the `closed_loop.json` report);
//!   [`fly_trimmed_with`] with a smooth update and a Kalman filter's estimates.
//! - [`smooth`]: [`FlyControl`] (the scenario's `[control]`, `--update`, `--delay`,
//!   `--estimate`), the blended design chain and `estimation.csv`.
//! - [`command`]: [`CommandProfile`] (`danaus fly --command FILE`: the trim family's
//!   grid, the outer loop, segments and waypoints), [`fly_command`] -> [`CommandFlight`]
//!   (the tracking per leg for `command.json`, per wingbeat for `command.csv`);
//!   [`command_files`]: those files and the profile's warnings.
//! - [`abdomen`]: [`closed_loop_abdomen`], Fig. 13 for the free thorax (62) in closed
//!   loop, the default of `danaus abdomen-study` for (62).
//! - [`monte_carlo`](mod@monte_carlo): [`monte_carlo_shard`] over perturbed starts, one
//!   shard `I/N` at a time, [`MonteCarloTable`] as CSV, its summary, and the merge of
//!   shards byte for byte into the unsharded result.
//! - [`robustness`]: [`Mismatch`] (`--mismatch`, `[control.robustness]`: the insect flown
//!   against the one designed on), the success tolerances, and
//!   [`region_of_attraction`] (success rate against perturbation size, Wilson intervals).

pub mod abdomen;
pub mod command;
#[cfg(feature = "figures")]
pub mod command_figure;
pub mod command_files;
pub mod design;
pub mod fly;
pub mod mismatch;
pub mod monte_carlo;
pub mod perturb;
pub mod robustness;
pub mod smooth;
pub mod trim;
pub mod wingbeats;

pub use abdomen::closed_loop_abdomen;
pub use command::{CommandFlight, CommandProfile, CommandReport, command_csv, fly_command};
pub use command_files::{add_command_files, command_warnings};
pub use design::{Controller as ControllerKind, FLY_CONTROLS};
pub use fly::{Flight, FlyRequest, WingbeatRecord, fly_trimmed, fly_trimmed_with};
pub use monte_carlo::{
    MonteCarloRow, MonteCarloSummary, MonteCarloTable, merge_monte_carlo, monte_carlo_shard,
};
pub use perturb::{Gust, Perturbation};
pub use robustness::{Mismatch, RegionOfAttraction, region_of_attraction};
pub use smooth::{EstimationRecord, EstimationReport, FlyControl, estimation_csv};
pub use trim::{Cost, RECORDED_FORWARD_VELOCITY, Target, TrimRequest, Trimmed, trim_scenario};
pub use trim::{JOINT_MEAN_SAMPLES, TrimmedReport};
