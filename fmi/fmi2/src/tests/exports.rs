//! The functions `export_fmi2!` generates, with and without `#[no_mangle]`, Co-Simulation
//! only and with Model Exchange.

use super::*;

/// The macro's functions, without `#[no_mangle]` so that nothing clashes in the test binary.
mod exported {
    crate::export_fmi2_cosimulation!(super::Oscillator, unmangled);
}

#[test]
fn the_exported_functions_run_a_simulation() {
    use exported::*;
    let importer = importer();
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
        let c = fmi2Instantiate(
            c"via-macro".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            importer.guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            &importer.functions,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 1, 1e-4, 0.0, 1, 1.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2SetReal(c, &FORCE, 1, &0.5), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for i in 0..4 {
            assert_eq!(fmi2DoStep(c, i as f64 * 0.25, 0.25, 1), OK);
        }
        let mut steps = 0;
        assert_eq!(fmi2GetInteger(c, &STEPS, 1, &mut steps), OK);
        assert_eq!(steps, 4);
        let mut t = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        );
        assert_eq!(t, 1.0);
        assert_eq!(fmi2DoStep(c, 1.0, 0.25, 1), ERROR); // past the stop time
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2Terminate(c), ERROR); // Instantiated: illegal
        fmi2FreeInstance(c);
    }
    let records = importer.recorder.records.lock().unwrap();
    assert_eq!(records.iter().filter(|r| r.status == ERROR).count(), 2);
}

/// The `#[no_mangle]` form: the glue exports no FMU of its own, so its test binary can hold
/// one with the C names.
mod exported_with_c_names {
    crate::export_fmi2_cosimulation!(super::Oscillator);

    extern "C" {
        // Resolved by the linker to the symbols above: proves their C names.
        fn fmi2GetVersion() -> *const std::ffi::c_char;
        fn fmi2Instantiate(
            name: super::fmi2String,
            fmu_type: super::fmi2Type,
            guid: super::fmi2String,
            resources: super::fmi2String,
            functions: *const super::fmi2CallbackFunctions,
            visible: super::fmi2Boolean,
            logging_on: super::fmi2Boolean,
        ) -> super::fmi2Component;
        fn fmi2FreeInstance(c: super::fmi2Component);
    }

    #[test]
    fn the_c_symbols_exist_under_their_standard_names() {
        let importer = super::importer();
        unsafe {
            assert_eq!(
                std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str(),
                Ok("2.0")
            );
            let c = fmi2Instantiate(
                c"by-symbol".as_ptr(),
                super::fmi2Type_fmi2CoSimulation,
                importer.guid.as_ptr(),
                std::ptr::null(),
                &importer.functions,
                0,
                0,
            );
            assert!(!c.is_null());
            fmi2FreeInstance(c);
        }
    }
}

mod exported_co_simulation_only {
    crate::export_fmi2!(super::CoSimOnly, unmangled);
}

mod exported_with_model_exchange {
    crate::export_fmi2!(super::Oscillator, model_exchange, unmangled);
}

#[test]
fn a_co_simulation_only_export_refuses_model_exchange_and_the_me_export_accepts_it() {
    let importer = importer();
    unsafe {
        let c = importer.instantiate(
            Some(exported_co_simulation_only::fmi2Instantiate),
            c"cs-only",
            fmi2Type_fmi2ModelExchange,
        );
        assert!(c.is_null());
        let c = importer.instantiate(
            Some(exported_co_simulation_only::fmi2Instantiate),
            c"cs-only",
            fmi2Type_fmi2CoSimulation,
        );
        assert!(!c.is_null());
        exported_co_simulation_only::fmi2FreeInstance(c);
    }
    {
        let records = importer.recorder.records.lock().unwrap();
        assert_eq!(records.len(), 1, "{records:?}");
        assert!(records[0].message.contains(
            "fmi2ModelExchange) is not supported: CoSimOnly implements Co-Simulation only"
        ));
    }
    use exported_with_model_exchange::*;
    unsafe {
        let c = importer.instantiate(Some(fmi2Instantiate), c"me", fmi2Type_fmi2ModelExchange);
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi2SetTime(c, 0.1), OK);
        let x = [-0.5, 1.0];
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 2), OK);
        let mut dx = [0.0; 2];
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx, [1.0, 0.5 - 0.5]);
        let mut z = 0.0;
        assert_eq!(fmi2GetEventIndicators(c, &mut z, 1), OK);
        assert_eq!(z, -0.5);
        let mut nominal = [0.0; 2];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), 2),
            OK
        );
        let mut states = [0.0; 2];
        assert_eq!(fmi2GetContinuousStates(c, states.as_mut_ptr(), 2), OK);
        assert_eq!(states, x);
        let (mut enter, mut terminate) = (1, 1);
        assert_eq!(
            fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
            OK
        );
        assert_eq!((enter, terminate), (0, 0));
        assert_eq!(fmi2EnterEventMode(c), OK);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(
            info.newDiscreteStatesNeeded, 1,
            "x changed sign: a crossing"
        );
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
        // the same library also instantiates Co-Simulation
        let c = importer.instantiate(Some(fmi2Instantiate), c"cs", fmi2Type_fmi2CoSimulation);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2SetTime(c, 0.1), ERROR);
        fmi2FreeInstance(c);
    }
}
