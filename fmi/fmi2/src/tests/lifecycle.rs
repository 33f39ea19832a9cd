//! Instantiation, freeing, independent instances and threads, panic containment.

use super::*;

#[test]
fn happy_path_steps_to_the_stop_time_and_reads_outputs() {
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(Some(1e-6), 0.0, Some(1.0)));
    fmu.expect_ok(fmu.set_real(X, 0.5));
    fmu.expect_ok(fmu.enter());
    fmu.expect_ok(fmu.set_real(FORCE, 0.2));
    fmu.expect_ok(fmu.exit());
    let mut t = 0.0;
    for _ in 0..10 {
        fmu.expect_ok(fmu.step(t, 0.1));
        t += 0.1; // accumulates round-off: 0.9999999999999999 after ten steps
    }
    assert_eq!(fmu.integer(STEPS), 10);
    // x' = v, v' = 0.2 - 0.5 v - x from x = 0.5, v = 0: x stays within [0.2, 0.5] and moves
    // towards the equilibrium 0.2 (exact solution at t = 1: x ≈ 0.383).
    let x = fmu.real(X);
    assert!((x - 0.383).abs() < 0.01, "x(1) = {x}");
    assert!(fmu.real(V) < 0.0);
    assert!(fmu.boolean(DAMPING_ON));
    assert_eq!(fmu.real(FORCE), 0.2);
    assert_eq!(
        fmu.last_successful_time(),
        (OK, t),
        "the importer's time is adopted"
    );
    // tolerance of fmi2SetupExperiment reached the model
    let model = &unsafe { Instance::<M>::from_component(fmu.c) }
        .unwrap()
        .model;
    assert_eq!(model.tolerance, Some(1e-6));
    fmu.expect_ok(fmu.terminate());
    assert_eq!(fmu.state(), State::Terminated);
    assert_eq!(fmu.real(X), x, "values stay readable after fmi2Terminate");
}

#[test]
fn types_platform_and_version() {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap();
    assert_eq!(text(ffi::get_types_platform()), "default");
    assert_eq!(text(ffi::get_version()), "2.0");
}

fn try_instantiate(
    name: Option<&CStr>,
    fmu_type: fmi2Type,
    guid: Option<&CStr>,
    functions: *const fmi2CallbackFunctions,
) -> fmi2Component {
    let p = |s: Option<&CStr>| s.map_or(ptr::null(), CStr::as_ptr);
    unsafe { ffi::instantiate::<M>(p(name), fmu_type, p(guid), ptr::null(), functions, 0, 0) }
}

#[test]
fn instantiate_refuses_bad_arguments_with_one_message() {
    let guid = CString::new(GUID).unwrap();
    let cs = fmi2Type_fmi2CoSimulation;
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let expect_refusal = |c: fmi2Component, needles: &[&str]| {
        assert!(c.is_null());
        let records = std::mem::take(&mut *recorder.records.lock().unwrap());
        assert_eq!(records.len(), 1, "{records:#?}");
        assert_eq!(records[0].status, ERROR);
        assert_eq!(records[0].category, "logStatusError");
        for needle in ["fmi2Instantiate"].iter().chain(needles) {
            assert!(
                records[0].message.contains(needle),
                "{needle:?} in {:?}",
                records[0].message
            );
        }
    };
    // Errors are logged even with loggingOn = fmi2False (the logger policy).
    let c = try_instantiate(Some(c"toy"), cs, Some(c"{another-guid}"), &functions);
    expect_refusal(c, &["fmuGUID = \"{another-guid}\"", GUID]);
    let c = try_instantiate(Some(c"toy"), cs, None, &functions);
    expect_refusal(c, &["fmuGUID is NULL"]);
    let c = try_instantiate(
        Some(c"toy"),
        fmi2Type_fmi2ModelExchange,
        Some(&guid),
        &functions,
    );
    expect_refusal(
        c,
        &["fmuType = 0", "fmi2ModelExchange", "Co-Simulation only"],
    );
    let c = try_instantiate(Some(c"toy"), 7, Some(&guid), &functions);
    expect_refusal(c, &["fmuType = 7"]);
    let c = try_instantiate(Some(c""), cs, Some(&guid), &functions);
    expect_refusal(c, &["instanceName is empty"]);
    let c = try_instantiate(None, cs, Some(&guid), &functions);
    expect_refusal(c, &["instanceName is NULL"]);
    // Without callbacks or a logger nothing can be said.
    assert!(try_instantiate(Some(c"toy"), cs, Some(&guid), ptr::null()).is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..functions
    };
    assert!(try_instantiate(Some(c"toy"), cs, Some(&guid), &no_logger).is_null());
    assert!(recorder.records.lock().unwrap().is_empty());
}

#[test]
fn instantiate_copies_its_string_and_callback_arguments() {
    let recorder = Recorder::default();
    let c = {
        let name = CString::new("short-lived name").unwrap();
        let guid = CString::new(GUID).unwrap();
        let functions = Box::new(callbacks(&recorder));
        try_instantiate(
            Some(&name),
            fmi2Type_fmi2CoSimulation,
            Some(&guid),
            &*functions,
        )
    }; // name, guid and the callback struct are gone
    assert!(!c.is_null());
    let status = unsafe { ffi::get_real::<M>(c, &X, 1, &mut 0.0) };
    assert_eq!(status, ERROR);
    let records = recorder.records.lock().unwrap().clone();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].instance, "short-lived name");
    unsafe { ffi::free_instance::<M>(c) };
}

#[test]
fn two_interleaved_instances_are_independent() {
    let a = Fmu::new("a", true);
    let b = Fmu::new("b", true);
    a.expect_ok(a.set_real(FORCE, 1.0));
    b.expect_ok(b.set_real(DAMPING, 2.0));
    a.init();
    b.init();
    for i in 0..5 {
        let t = i as f64 * 0.2;
        a.expect_ok(a.step(t, 0.2));
        b.expect_ok(b.step(t, 0.2));
    }
    assert_ne!(a.real(X), b.real(X));
    assert_eq!(a.real(FORCE), 1.0);
    assert_eq!(b.real(FORCE), 0.0);
    assert_eq!(b.real(DAMPING), 2.0);
    // An error in one leaves the other alone, and goes to its own logger under its own name.
    let (status, _) = a.get_real(99);
    assert_eq!(status, ERROR);
    let records = a.take();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].instance, "a");
    assert!(b.take().is_empty());
    assert_eq!(b.state(), State::StepComplete);
    b.expect_ok(b.step(1.0, 0.2));
}

fn simulate(name: &str, damping: f64, steps: usize) -> (f64, f64) {
    let fmu = Fmu::new(name, false);
    fmu.expect_ok(fmu.set_real(DAMPING, damping));
    fmu.init();
    for i in 0..steps {
        fmu.expect_ok(fmu.step(i as f64 * 0.01, 0.01));
    }
    (fmu.real(X), fmu.real(V))
}

#[test]
fn instances_on_two_threads_compute_what_they_compute_alone() {
    let alone = [simulate("alone-1", 0.1, 500), simulate("alone-2", 0.7, 500)];
    let threads: Vec<_> = [0.1, 0.7]
        .into_iter()
        .enumerate()
        .map(|(i, d)| std::thread::spawn(move || simulate(&format!("thread-{i}"), d, 500)))
        .collect();
    let together: Vec<_> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(together, alone);
}

#[test]
fn a_panicking_model_makes_the_instance_fatal_and_only_free_works() {
    let fmu = Fmu::failing(4, 0.05);
    fmu.expect_one(
        fmu.step(0.0, 0.1),
        FATAL,
        &[
            "fmi2DoStep",
            "panic",
            "toy model panicked at t = 0.05",
            "only be freed",
        ],
    );
    assert_eq!(fmu.state(), State::Fatal);
    for name in [
        "fmi2GetReal",
        "fmi2Reset",
        "fmi2Terminate",
        "fmi2SetDebugLogging",
        "fmi2GetRealStatus",
    ] {
        fmu.expect_error(
            invoke(fmu.c, name),
            &[name, "illegal call sequence", "Fatal"],
        );
        assert_eq!(fmu.state(), State::Fatal);
    }
    // Drop frees it.
}

#[test]
fn thousands_of_instantiate_free_cycles() {
    let importer = importer();
    for i in 0..5000 {
        let name = CString::new(format!("cycle-{i}")).unwrap();
        let c = try_instantiate(
            Some(&name),
            fmi2Type_fmi2CoSimulation,
            Some(&importer.guid),
            &importer.functions,
        );
        assert!(!c.is_null());
        unsafe {
            assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::do_step::<M>(c, 0.0, 0.001, 1), OK);
            ffi::free_instance::<M>(c);
        }
    }
    assert!(importer.recorder.records.lock().unwrap().is_empty());
}
