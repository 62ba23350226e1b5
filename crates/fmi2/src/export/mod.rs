//! The export layer: every FMI 2.0 common and Co-Simulation function, and
//! every FMI 3.0 function (Co-Simulation supported, the rest refused), for any
//! [`Model`](crate::Model), with the standard's state machine (§4.2.4), checks
//! of every pointer and value, logging through the importer's callback, FMU
//! state handling and no unwinding across the C boundary.
//! [`export_fmu!`](crate::export_fmu) emits the `extern "C"` symbols that call
//! into it.
//!
//! Policy: a refused call returns `fmi2Error`, logs a message naming the problem,
//! changes no value, and moves the instance to the error state, as the standard
//! prescribes; from there `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance`
//! continue. A panic (a bug) moves it to the fatal state.
//!
//! One concern per file:
//!
//! | file | concern |
//! |---|---|
//! | `phase.rs` | the lifecycle states and the masks of where each function is allowed |
//! | `instance.rs` | the instance, the guard every call passes (`call`), instantiate and free |
//! | `registry.rs` | the live-instance registry that makes a second free harmless |
//! | `logging.rs` | log categories, the logger call, `fmi2SetDebugLogging` |
//! | `args.rs` | NULL checks of C arrays and strings |
//! | `index.rs` | value reference → variable, and who may be set when |
//! | `values.rs` | `fmi2Get*`/`fmi2Set*` for the scalar types |
//! | `lifecycle.rs` | setup, initialization, terminate, reset |
//! | `cosim.rs` | `fmi2DoStep`, the status functions, the unsupported derivatives |
//! | `fmi3.rs` | what FMI 3.0 adds or refuses; the rest of FMI 3.0 is the code above under fmi3 names |
//! | `state.rs` | FMU states: ownership, snapshot, decoding and validation |
//! | `framing.rs` | the serialized-state byte format and its CRC |
//! | `uri.rs` | `fmuResourceLocation` → path, Unix and Windows |
//! | `macros.rs` | `export_fmu!` |
//! | `macros3.rs` | `export_fmu3!`, the 75 FMI 3.0 symbols (`export_fmu!` emits them too) |

mod args;
mod cosim;
pub mod fmi3;
pub mod framing;
mod index;
mod instance;
mod lifecycle;
mod logging;
mod macros;
mod macros3;
mod phase;
mod registry;
mod state;
#[cfg(test)]
mod test_model;
#[cfg(test)]
mod tests;
pub mod uri;
mod values;

pub use cosim::{
    cancel_step, do_step, get_directional_derivative, get_real_output_derivatives, get_status,
    set_real_input_derivatives, status,
};
pub use instance::{Inspection, Instance, free_instance, get_types_platform, get_version, inspect, instantiate};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, exit_initialization_mode_as, reset, reset_as,
    setup_experiment, terminate, terminate_as,
};
pub use logging::{LOG_CATEGORIES, set_debug_logging, set_debug_logging_as};
pub use phase::Phase;
pub use registry::{QUARANTINE, release_quarantine};
pub use state::{
    check_serialized, deserialize_fmu_state, deserialize_fmu_state_as, free_fmu_state, free_fmu_state_as,
    get_fmu_state, get_fmu_state_as, serialize_fmu_state, serialize_fmu_state_as, serialized_fmu_state_size,
    serialized_fmu_state_size_as, set_fmu_state, set_fmu_state_as,
};
pub use uri::resource_path;
pub use values::{get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string};
