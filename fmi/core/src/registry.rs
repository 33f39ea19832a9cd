//! The registry of FMU-state pointers of one instance: each FMU state handed to the importer
//! is a boxed, tagged snapshot of the glue's type, and a pointer that is not one of the
//! instance's live snapshots is refused without being dereferenced.

/// A value handed to the importer as an opaque FMU-state pointer: it carries a tag that
/// [`Registry`] checks before trusting an address and clears when it frees the value.
pub trait Tagged {
    /// The tag of a live value.
    const TAG: u64;
    fn tag(&self) -> u64;
    fn clear_tag(&mut self);
}

/// The FMU states an instance created and has not freed (shared by the FMI 2.0 and FMI 3.0
/// glue: an FMU-state pointer is a `*mut T` of the glue's snapshot type `T`).
#[derive(Debug)]
pub struct Registry {
    addresses: Vec<usize>,
    /// The functions that create FMU states, for messages.
    creators: &'static str,
}

impl Registry {
    /// An empty registry; `creators` names the functions that create FMU states.
    pub fn new(creators: &'static str) -> Self {
        Registry {
            addresses: Vec::new(),
            creators,
        }
    }

    /// Hands `snapshot` to the importer: into `*slot`, reusing the snapshot already there when
    /// `*slot` is non-NULL (and one of ours).
    pub fn store<T: Tagged>(
        &mut self,
        slot: &mut *mut std::ffi::c_void,
        snapshot: T,
    ) -> Result<(), String> {
        if slot.is_null() {
            let raw = Box::into_raw(Box::new(snapshot));
            self.addresses.push(raw as usize);
            *slot = raw.cast();
            return Ok(());
        }
        let existing = self
            .get::<T>(*slot)
            .map_err(|why| format!("*FMUstate {why}"))?;
        *existing = snapshot;
        Ok(())
    }

    /// The snapshot behind `p`, if this instance created it and has not freed it.
    pub fn get<'a, T: Tagged>(&self, p: *mut std::ffi::c_void) -> Result<&'a mut T, String> {
        if p.is_null() {
            return Err("is NULL".into());
        }
        if !self.addresses.contains(&(p as usize)) {
            return Err(format!(
                "= {p:p} is not an FMU state of this instance (one returned by its \
                 {} and not yet freed)",
                self.creators
            ));
        }
        // SAFETY: the address is one of our live boxes of `T` (an instance registers
        // snapshots of one type only).
        let snapshot = unsafe { &mut *(p as *mut T) };
        if snapshot.tag() != T::TAG {
            return Err(format!("= {p:p} is a corrupted FMU state (bad magic tag)"));
        }
        Ok(snapshot)
    }

    /// Frees the snapshot behind `p` (which must be ours).
    pub fn free<T: Tagged>(&mut self, p: *mut std::ffi::c_void) -> Result<(), String> {
        let snapshot = self.get::<T>(p)?;
        snapshot.clear_tag();
        self.addresses.retain(|&a| a != p as usize);
        // SAFETY: created by `Box::into_raw` in `store`, removed from the registry above.
        drop(unsafe { Box::from_raw(p as *mut T) });
        Ok(())
    }

    /// Frees every snapshot still registered (from `FreeInstance`).
    pub fn free_all<T: Tagged>(&mut self) {
        for address in std::mem::take(&mut self.addresses) {
            // SAFETY: as in `free`.
            let mut boxed = unsafe { Box::from_raw(address as *mut T) };
            boxed.clear_tag();
            drop(boxed);
        }
    }

    /// How many snapshots are registered.
    pub fn len(&self) -> usize {
        self.addresses.len()
    }

    pub fn is_empty(&self) -> bool {
        self.addresses.is_empty()
    }
}

/// The live value behind an opaque pointer the glue handed to the importer (an instance):
/// `None` for NULL or a pointer whose tag is not `T::TAG` (freed, or not one of ours).
///
/// # Safety
/// `p` must be NULL or a pointer returned by [`into_raw`] for a `T`, not yet freed.
pub unsafe fn live<'a, T: Tagged>(p: *mut std::ffi::c_void) -> Option<&'a mut T> {
    let value = unsafe { (p as *mut T).as_mut()? };
    (value.tag() == T::TAG).then_some(value)
}

/// A boxed value as the opaque pointer handed to the importer.
pub fn into_raw<T>(value: Box<T>) -> *mut std::ffi::c_void {
    Box::into_raw(value).cast()
}

/// Frees the value behind `p` (a no-op for NULL or a pointer that is not a live `T`); a
/// panicking `Drop` does not unwind into the importer.
///
/// # Safety
/// As for [`live`]; `p` must not be used afterwards.
pub unsafe fn free_live<T: Tagged>(p: *mut std::ffi::c_void) {
    if let Some(value) = unsafe { live::<T>(p) } {
        value.clear_tag();
        let boxed = unsafe { Box::from_raw(value as *mut T) };
        let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(move || drop(boxed)));
    }
}
