#pragma once

namespace afm::app {

/// The CPUs this process may run on: its affinity mask (mpirun binds each rank to one core by
/// default, Slurm to the task's CPUs), else the hardware threads. The default of every
/// --threads option.
int usable_cpus();

} // namespace afm::app
