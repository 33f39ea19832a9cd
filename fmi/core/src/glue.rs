//! What both glues' instances offer the version-neutral bodies of the calls that do not
//! depend on the FMI version's types: logging settings, termination, reset and the six
//! FMU-state functions ([`Glue`]); the bodies themselves; and [`common_calls!`], which
//! writes each glue's thin `extern`-facing functions of them from one place.
//!
//! # Safety
//! As for [`crate::pointers`]: the importer passes pointers that are NULL or valid for the
//! lengths it passes, and FMU-state pointers are checked against the instance's registry
//! before they are used.

#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_void};

use crate::logging::CategoryFilter;
use crate::pointers::{c_strings, input, out_value, output};
use crate::registry::{Registry, Tagged};
use crate::Failure;

/// An FMU-state snapshot of a glue: its bytes and back (the envelope is [`crate::serial`]'s).
pub trait Snapshot: Tagged + Sized {
    fn to_bytes(&self) -> Vec<u8>;
    /// The snapshot of bytes written by [`Self::to_bytes`], or why they are refused.
    fn from_bytes(bytes: &[u8]) -> Result<Self, String>;
}

/// One glue's instance, as the version-neutral bodies see it.
pub trait Glue {
    type Snapshot: Snapshot;
    /// The FMU-state argument as the header spells it (`FMUstate`, `FMUState`).
    const FMU_STATE: &'static str;
    /// The function that tells the size of a serialized state, for messages.
    const SIZE_FUNCTION: &'static str;

    fn filter_mut(&mut self) -> &mut CategoryFilter;
    fn registry(&mut self) -> &mut Registry;
    /// A snapshot of the instance now.
    fn snapshot(&self) -> Self::Snapshot;
    /// Restores `snapshot` (state machine, experiment, clock and model), or says why this
    /// instance cannot be in its state.
    fn restore(&mut self, snapshot: &Self::Snapshot) -> Result<(), Failure>;
    /// The experiment (already checked) into the instance and the model, with the version's
    /// own bookkeeping (FMI 2.0: the last successful time; FMI 3.0: Initialization Mode).
    fn set_experiment(&mut self, start_time: f64, stop_time: Option<f64>, tolerance: Option<f64>);
    /// The state machine to Terminated.
    fn terminate(&mut self);
    /// Start values, experiment defaults, state Instantiated; the logging settings stay.
    fn reset(&mut self);
}

/// `fmi2SetupExperiment`, and the experiment of `fmi3EnterInitializationMode` (the same
/// three settings): checked ([`crate::setting::check_experiment`]), then set.
pub fn setup_experiment<I: Glue>(
    inst: &mut I,
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Result<(), Failure> {
    crate::setting::check_experiment(tolerance, start_time, stop_time).map_err(Failure::error)?;
    inst.set_experiment(start_time, stop_time, tolerance);
    Ok(())
}

/// `SetDebugLogging`: the categories checked (each non-NULL, each known) before any changes.
pub unsafe fn set_debug_logging<I: Glue>(
    inst: &mut I,
    logging_on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Result<(), Failure> {
    let names = unsafe { c_strings(categories, n_categories, "categories", "nCategories")? };
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    inst.filter_mut()
        .set_debug_logging(logging_on, &names)
        .map_err(Failure::error)
}

fn stored<'a, I: Glue>(
    inst: &mut I,
    fmu_state: *mut c_void,
) -> Result<&'a mut I::Snapshot, Failure> {
    inst.registry()
        .get::<I::Snapshot>(fmu_state)
        .map_err(|why| Failure::error(format!("argument {} {why}", I::FMU_STATE)))
}

/// `GetFMUstate`: a new snapshot into `*fmu_state`, reusing the one there if it is ours.
pub unsafe fn get_fmu_state<I: Glue>(
    inst: &mut I,
    fmu_state: *mut *mut c_void,
) -> Result<(), Failure> {
    let slot = unsafe { out_value(fmu_state, I::FMU_STATE)? };
    let snapshot = inst.snapshot();
    inst.registry()
        .store(slot, snapshot)
        .map_err(Failure::error)
}

/// `SetFMUstate`: also the way out of the Error state, to a state saved before the error.
pub unsafe fn set_fmu_state<I: Glue>(inst: &mut I, fmu_state: *mut c_void) -> Result<(), Failure> {
    let snapshot = stored(inst, fmu_state)?;
    inst.restore(snapshot)
}

/// `FreeFMUstate`: freeing a NULL state is a no-op; `*fmu_state` is NULL afterwards.
pub unsafe fn free_fmu_state<I: Glue>(
    inst: &mut I,
    fmu_state: *mut *mut c_void,
) -> Result<(), Failure> {
    let slot = unsafe { out_value(fmu_state, I::FMU_STATE)? };
    if slot.is_null() {
        return Ok(());
    }
    inst.registry()
        .free::<I::Snapshot>(*slot)
        .map_err(|why| Failure::error(format!("*{} {why}", I::FMU_STATE)))?;
    *slot = std::ptr::null_mut();
    Ok(())
}

pub unsafe fn serialized_fmu_state_size<I: Glue>(
    inst: &mut I,
    fmu_state: *mut c_void,
    size: *mut usize,
) -> Result<(), Failure> {
    let size = unsafe { out_value(size, "size")? };
    *size = stored(inst, fmu_state)?.to_bytes().len();
    Ok(())
}

/// The importer's `serializedState` buffer of `size` elements of the header's one-byte type,
/// as bytes to write.
unsafe fn serialized_bytes_mut<'a, B>(p: *mut B, size: usize) -> Result<&'a mut [u8], Failure> {
    const { assert!(size_of::<B>() == 1) };
    unsafe { output(p.cast::<u8>(), size, "serializedState", "size") }
}

/// The same buffer as bytes to read.
unsafe fn serialized_bytes<'a, B>(p: *const B, size: usize) -> Result<&'a [u8], Failure> {
    const { assert!(size_of::<B>() == 1) };
    unsafe { input(p.cast::<u8>(), size, "serializedState", "size") }
}

/// Writes the bytes of `fmu_state` to the first bytes of `serialized_state` (`size` may be
/// larger than needed); the bytes are the header's one-byte type.
pub unsafe fn serialize_fmu_state<I: Glue, B>(
    inst: &mut I,
    fmu_state: *mut c_void,
    serialized_state: *mut B,
    size: usize,
) -> Result<(), Failure> {
    let out = unsafe { serialized_bytes_mut(serialized_state, size)? };
    let bytes = stored(inst, fmu_state)?.to_bytes();
    if size < bytes.len() {
        return Err(Failure::error(format!(
            "size = {size} is smaller than the {} bytes of the serialized state (ask {})",
            bytes.len(),
            I::SIZE_FUNCTION
        )));
    }
    out[..bytes.len()].copy_from_slice(&bytes);
    Ok(())
}

/// Checks the bytes (magic, format and state versions, GUID, length, checksum, every field)
/// and makes an FMU state of them, reusing `*fmu_state` when it is non-NULL.
pub unsafe fn deserialize_fmu_state<I: Glue, B>(
    inst: &mut I,
    serialized_state: *const B,
    size: usize,
    fmu_state: *mut *mut c_void,
) -> Result<(), Failure> {
    let bytes = unsafe { serialized_bytes(serialized_state, size)? };
    let slot = unsafe { out_value(fmu_state, I::FMU_STATE)? };
    let snapshot = I::Snapshot::from_bytes(bytes)
        .map_err(|why| Failure::error(format!("serializedState ({size} bytes) refused: {why}")))?;
    inst.registry()
        .store(slot, snapshot)
        .map_err(Failure::error)
}

/// The thin functions of the calls whose bodies are [`Glue`]'s, for a glue whose `ffi`
/// module has `run::<M>(instance, &spec, body)`, `OK`, `state_machine` (with the entries
/// `SET_DEBUG_LOGGING`, `TERMINATE`, `RESET` and the six FMU-state ones) and `Instance<M>`
/// implementing [`Glue`] in scope. The arguments: the header's instance, status, FMU-state,
/// boolean, string, byte and real types, and the name and state-machine entry of the
/// function that sets the experiment (`fmi2SetupExperiment`, `fmi3EnterInitializationMode`).
#[doc(hidden)]
#[macro_export]
macro_rules! common_calls {
    ($instance:ty, $status:ty, $fmu_state:ty, $boolean:ty, $string:ty, $byte:ty, $real:ty;
     experiment: $experiment:ident $experiment_spec:ident) => {
        $crate::common_calls!(@rows $instance, $status;
            $experiment(tolerance_defined: $boolean, tolerance: $real, start_time: $real,
                stop_time_defined: $boolean, stop_time: $real) $experiment_spec
                => setup_experiment((tolerance_defined != 0).then_some(tolerance), start_time,
                    (stop_time_defined != 0).then_some(stop_time));
            set_debug_logging(logging_on: $boolean, n: usize, categories: *const $string)
                SET_DEBUG_LOGGING => set_debug_logging(logging_on != 0, n, categories);
            terminate() TERMINATE => terminate();
            reset() RESET => reset();
            get_fmu_state(s: *mut $fmu_state) GET_FMU_STATE => get_fmu_state(s);
            set_fmu_state(s: $fmu_state) SET_FMU_STATE => set_fmu_state(s);
            free_fmu_state(s: *mut $fmu_state) FREE_FMU_STATE => free_fmu_state(s);
            serialized_fmu_state_size(s: $fmu_state, size: *mut usize)
                SERIALIZED_FMU_STATE_SIZE => serialized_fmu_state_size(s, size);
            serialize_fmu_state(s: $fmu_state, bytes: *mut $byte, size: usize)
                SERIALIZE_FMU_STATE => serialize_fmu_state(s, bytes, size);
            deserialize_fmu_state(bytes: *const $byte, size: usize, s: *mut $fmu_state)
                DESERIALIZE_FMU_STATE => deserialize_fmu_state(bytes, size, s);
        );
    };
    (@rows $instance:ty, $status:ty;
     $($name:ident($($arg:ident: $ty:ty),*) $spec:ident => $body:ident($($e:expr),*);)*) => {$(
        pub unsafe fn $name<M: $crate::CoSimModel>(c: $instance, $($arg: $ty),*) -> $status {
            unsafe {
                run::<M>(c, &state_machine::$spec, |inst| {
                    $crate::common_calls!(@body inst, $body($($e),*));
                    OK
                })
            }
        }
    )*};
    (@body $inst:ident, terminate()) => { $crate::glue::Glue::terminate($inst) };
    (@body $inst:ident, reset()) => { $crate::glue::Glue::reset($inst) };
    (@body $inst:ident, $body:ident($($e:expr),*)) => { $crate::glue::$body($inst, $($e),*)? };
}

/// [`Tagged`](crate::registry::Tagged) for a glue's `$ty<M>` (its instance or its FMU-state
/// snapshot), whose field `magic` holds the tag `$tag` while the value is live.
#[doc(hidden)]
#[macro_export]
macro_rules! impl_tagged {
    ($ty:ident, $tag:expr) => {
        impl<M: $crate::CoSimModel> $crate::registry::Tagged for $ty<M> {
            const TAG: u64 = $tag;
            fn tag(&self) -> u64 {
                self.magic
            }
            fn clear_tag(&mut self) {
                self.magic = 0;
            }
        }
    };
}

/// The frame of a glue's instance ([`crate::frame::Frame`] and the `run` of every function)
/// and the [`crate::registry::Tagged`], [`Glue`] and [`crate::model_exchange::Glue`] impls of
/// its `Instance<M>` (in scope with its `Snapshot<M>`, `Logger`, `State`, `FnSpec` and `MAGIC`;
/// its interface has `kind()` and `name()`; its `Clock` has `Clock::at(time)`),
/// whose fields are named alike in both glues: `magic`, `logger.filter`, `fmu_states`,
/// `state`, `experiment`, `model`, `clock.time`, `clock.terminated`; its
/// inherent `restore` (with the version's check) and `on_setup_experiment` (what the version
/// sets besides the experiment and the clock's time) do the rest. Also the instance's
/// `Drop` (its FMU states freed), the raw-pointer functions (`from`/`into` the C handle,
/// named as the arguments say, `free`), `model()`, `saved()` and `put_back()`. The arguments:
/// the header's instance and status types and statuses, the interface kind, how messages say
/// how an instance was instantiated, the header's spelling of the FMU-state argument, the
/// C names of the size inquiry and of `CompletedIntegratorStep`, and the names of the
/// raw-pointer functions.
#[doc(hidden)]
#[macro_export]
macro_rules! impl_glue {
    (handle: $handle:ty, status: $status:ty, discard: $discard:expr, error: $error:expr,
     fatal: $fatal:expr, kind: $kind:ty, instantiated: $instantiated:literal,
     fmu_state: $fmu_state:literal, size_function: $size_function:literal,
     completed_integrator_step: $completed_integrator_step:literal,
     raw: $from_raw:ident $into_raw:ident) => {
        impl<M: $crate::CoSimModel> $crate::frame::Frame for Instance<M> {
            type Status = $status;
            type State = State;
            type Kind = $kind;
            type Failure = $crate::Failure;
            const DISCARD: $status = $discard;
            const ERROR: $status = $error;
            const FATAL: $status = $fatal;

            fn state_mut(&mut self) -> &mut State {
                &mut self.state
            }

            fn kind(&self) -> $kind {
                self.interface.kind()
            }

            fn instantiated(&self) -> String {
                format!(concat!($instantiated, " {}"), self.interface.name())
            }

            fn log(&self, category: $crate::LogCategory, message: &str) {
                $crate::logging::Log::log(&self.logger, category, message);
            }

            fn error(message: String) -> $crate::Failure {
                $crate::Failure::error(message)
            }

            fn into_parts(failure: $crate::Failure) -> ($status, String) {
                let status = match failure.severity {
                    $crate::Severity::Discard => $discard,
                    $crate::Severity::Error => $error,
                };
                (status, failure.message)
            }
        }

        /// The frame of every function that takes an instance: NULL/foreign pointer check,
        /// then the core's frame (the state-machine check, the body, one log message per
        /// failure, panics turned into Fatal). Nothing unwinds out of here.
        ///
        /// # Safety
        /// `c` must be NULL or a live instance of this FMU; the body's own pointer arguments
        /// are its responsibility.
        pub(crate) unsafe fn run<M: $crate::CoSimModel>(
            c: $handle,
            spec: &FnSpec,
            body: impl FnOnce(&mut Instance<M>) -> Result<$status, $crate::Failure>,
        ) -> $status {
            unsafe { $crate::frame::run_raw(c, spec, body) }
        }

        $crate::impl_tagged!(Instance, MAGIC);

        impl<M: $crate::CoSimModel> Drop for Instance<M> {
            fn drop(&mut self) {
                self.fmu_states.free_all::<Snapshot<M>>();
            }
        }

        impl<M: $crate::CoSimModel> Instance<M> {
            /// The instance behind `c`, or `None` for NULL or a pointer that is not a live
            /// instance.
            ///
            /// # Safety
            /// `c` must be NULL or a pointer that the instance's conversion into the C handle
            /// returned, not yet freed.
            pub unsafe fn $from_raw<'a>(c: $handle) -> Option<&'a mut Self> {
                unsafe { $crate::registry::live(c) }
            }

            /// The model inside (for a model's own tests, which look behind the C functions).
            pub fn model(&self) -> &M {
                &self.model
            }

            pub(crate) fn $into_raw(self: Box<Self>) -> $handle {
                $crate::registry::into_raw(self)
            }

            /// Frees the instance behind `c` (a no-op for NULL or a pointer that is not an
            /// instance).
            ///
            /// # Safety
            /// As for the conversion from the C handle; `c` must not be used afterwards.
            pub(crate) unsafe fn free(c: $handle) {
                unsafe { $crate::registry::free_live::<Self>(c) }
            }

            /// The parts of this instance an FMU state saves.
            pub(crate) fn saved(&self) -> $crate::snapshot::Saved<State, Clock, M> {
                $crate::snapshot::Saved {
                    state: self.state,
                    experiment: self.experiment,
                    clock: self.clock,
                    model: self.model.clone(),
                }
            }

            /// Puts back the parts an FMU state saved (see [`Self::saved`]).
            pub(crate) fn put_back(&mut self, saved: &$crate::snapshot::Saved<State, Clock, M>) {
                self.model = saved.model.clone();
                self.experiment = saved.experiment;
                self.clock = saved.clock;
                self.state = saved.state;
            }
        }

        impl<M: $crate::CoSimModel> $crate::glue::Glue for Instance<M> {
            type Snapshot = Snapshot<M>;
            const FMU_STATE: &'static str = $fmu_state;
            const SIZE_FUNCTION: &'static str = $size_function;

            fn filter_mut(&mut self) -> &mut $crate::logging::CategoryFilter {
                &mut self.logger.filter
            }

            fn registry(&mut self) -> &mut $crate::registry::Registry {
                &mut self.fmu_states
            }

            fn snapshot(&self) -> Snapshot<M> {
                Snapshot::of(self)
            }

            fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), $crate::Failure> {
                Instance::restore(self, snapshot)
            }

            fn set_experiment(&mut self, start: f64, stop: Option<f64>, tolerance: Option<f64>) {
                self.experiment.start_time = start;
                self.experiment.stop_time = stop;
                self.clock.time = start;
                Instance::on_setup_experiment(self, start);
                self.model.setup_experiment(start, tolerance);
            }

            fn terminate(&mut self) {
                self.state = State::Terminated;
            }

            /// Start values, experiment defaults, clock at 0, state Instantiated; the logging
            /// settings stay as the importer set them.
            fn reset(&mut self) {
                self.model = M::new();
                self.experiment = $crate::snapshot::Experiment::default();
                self.clock = Clock::at(0.0);
                self.state = State::Instantiated;
            }
        }

        impl<M: $crate::ModelExchange> $crate::model_exchange::Glue for Instance<M> {
            type Model = M;
            type Logger = Logger;
            const COMPLETED_INTEGRATOR_STEP: &'static str = $completed_integrator_step;

            fn parts(&mut self) -> $crate::model_exchange::Parts<'_, M, Logger> {
                $crate::model_exchange::Parts {
                    model: &mut self.model,
                    logger: &self.logger,
                    time: &mut self.clock.time,
                    terminated: &mut self.clock.terminated,
                }
            }

            fn to_continuous_time_mode(&mut self) {
                self.state = State::ContinuousTimeMode;
            }
        }
    };
}

/// One generic C entry per model bound, all of one signature: for a function that an FMU
/// exports in two forms, Co-Simulation only (`M: CoSimModel`) and with Model Exchange
/// (`M: ModelExchange`), which differ only in a value the shared body gets (the FMU's
/// interface types, its number of event indicators). The signature and the body are written
/// once; each row gives the entry's docs, its name, its bound and the value, bound to the
/// body's pattern:
///
/// ```ignore
/// fmi_core::entries_per_bound! {
///     (instance_name: fmi2String, /* ... */) -> fmi2Component;
///     |model_exchange| unsafe { instantiate_as::<M>(instance_name, /* ... */, model_exchange) };
///     /// Co-Simulation only.
///     instantiate<CoSimModel>: false;
///     instantiate_me<ModelExchange>: true;
/// }
/// ```
#[doc(hidden)]
#[macro_export]
macro_rules! entries_per_bound {
    ($params:tt -> $ret:ty; |$value:pat_param| $body:block;
     $($(#[$doc:meta])* $name:ident<$bound:ident>: $arg:expr;)*) => {$(
        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        pub unsafe fn $name<M: $bound> $params -> $ret {
            let $value = $arg;
            $body
        }
    )*};
}
