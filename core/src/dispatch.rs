//! Which instruction set the slice kernels run with, chosen at run time.
//!
//! A user's `cargo build` targets baseline x86-64 (SSE2, two lanes); the machine may have
//! AVX2 (four) or AVX-512F (eight). With the optional `std` feature on x86_64, every
//! dispatched kernel (the slice kernels of [`crate::vmath`], the sums of [`crate::ess`])
//! is compiled three times, for the build's own target and with AVX2 and AVX-512F
//! enabled, and runs the widest the CPU has. The three copies are the same Rust
//! operations in the same order: no fused multiply-add (Rust never contracts `a * b + c`,
//! whatever the target features), IEEE-754 rounding of each `+ - * /`, integer and bit
//! operations, so they give the same bits; only the number of lanes differs. Without the
//! feature (`no_std` users, wasm32), the kernels run as built: simd128 on wasm is a build
//! choice, since a wasm engine refuses a module with instructions it lacks.
//!
//! The only `unsafe` of the crate is here, in the crate-private `dispatched!` macro, and
//! only with `std` on x86_64 (without it the crate forbids `unsafe`): calling a function
//! compiled for AVX2 or AVX-512F is sound only on a CPU that has it, and each such call is
//! reached only through [`kernel_path`], which returns a path only after the CPU reported
//! the feature.

/// A way a dispatched kernel can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelPath {
    /// As compiled: the build's target features (SSE2 for a default x86_64 build, simd128
    /// or scalar on wasm32, whatever `-C target-cpu` chose).
    Build,
    /// x86_64 with AVX2 enabled (four f64 lanes).
    Avx2,
    /// x86_64 with AVX-512F enabled (eight f64 lanes).
    Avx512,
}

impl KernelPath {
    /// Every path, narrowest first.
    pub const ALL: [KernelPath; 3] = [KernelPath::Build, KernelPath::Avx2, KernelPath::Avx512];

    /// Stable name (the bench's results JSON, test output).
    pub fn name(self) -> &'static str {
        match self {
            KernelPath::Build => "build",
            KernelPath::Avx2 => "avx2",
            KernelPath::Avx512 => "avx512f",
        }
    }

    /// Whether this build can run the path on this machine: `Build` always; the others
    /// only with the `std` feature on an x86_64 CPU that reports the feature.
    pub fn supported(self) -> bool {
        match self {
            KernelPath::Build => true,
            KernelPath::Avx2 => detect::avx2(),
            KernelPath::Avx512 => detect::avx512f(),
        }
    }
}

/// The path the dispatched kernels take on this thread: the one forced by
/// [`with_kernel_path`] if any, else the widest the machine supports.
pub fn kernel_path() -> KernelPath {
    if let Some(path) = detect::forced() {
        return path;
    }
    if KernelPath::Avx512.supported() {
        KernelPath::Avx512
    } else if KernelPath::Avx2.supported() {
        KernelPath::Avx2
    } else {
        KernelPath::Build
    }
}

/// Runs `f` with the dispatched kernels forced onto `path` on this thread (the tests run
/// the golden digests on every path the machine has); `None` if the machine or the build
/// cannot run `path`, in which case `f` is not called. Other threads are unaffected.
pub fn with_kernel_path<R>(path: KernelPath, f: impl FnOnce() -> R) -> Option<R> {
    if !path.supported() {
        return None;
    }
    Some(detect::forcing(path, f))
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
mod detect {
    use super::KernelPath;
    use core::cell::Cell;

    std::thread_local! {
        static FORCED: Cell<Option<KernelPath>> = const { Cell::new(None) };
    }

    pub(super) fn avx2() -> bool {
        std::is_x86_feature_detected!("avx2")
    }

    pub(super) fn avx512f() -> bool {
        std::is_x86_feature_detected!("avx512f")
    }

    pub(super) fn forced() -> Option<KernelPath> {
        FORCED.with(Cell::get)
    }

    pub(super) fn forcing<R>(path: KernelPath, f: impl FnOnce() -> R) -> R {
        // Restored on the way out, unwinding included, so a failing test leaves no path
        // forced on its thread.
        struct Restore(Option<KernelPath>);
        impl Drop for Restore {
            fn drop(&mut self) {
                FORCED.with(|c| c.set(self.0));
            }
        }
        let _restore = Restore(FORCED.with(|c| c.replace(Some(path))));
        f()
    }
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
mod detect {
    use super::KernelPath;

    pub(super) fn avx2() -> bool {
        false
    }

    pub(super) fn avx512f() -> bool {
        false
    }

    pub(super) fn forced() -> Option<KernelPath> {
        None
    }

    pub(super) fn forcing<R>(_path: KernelPath, f: impl FnOnce() -> R) -> R {
        f()
    }
}

/// Defines `fn $name` (with the visibility given) that runs `$imp` (an `#[inline(always)]` function with the same
/// signature) on [`kernel_path`]'s path: `$imp` is inlined into a copy compiled with AVX2
/// and one with AVX-512F, beside the build's own.
macro_rules! dispatched {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? = $imp:path;
    ) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            #[allow(unsafe_code)]
            {
                #[target_feature(enable = "avx2")]
                unsafe fn avx2($($arg: $ty),*) $(-> $ret)? {
                    $imp($($arg),*)
                }
                #[target_feature(enable = "avx512f")]
                unsafe fn avx512($($arg: $ty),*) $(-> $ret)? {
                    $imp($($arg),*)
                }
                match $crate::dispatch::kernel_path() {
                    // SAFETY: `kernel_path` returns `Avx512` only when the CPU reports
                    // AVX-512F (`KernelPath::supported`), the one feature `avx512` uses.
                    $crate::dispatch::KernelPath::Avx512 => return unsafe { avx512($($arg),*) },
                    // SAFETY: likewise for AVX2.
                    $crate::dispatch::KernelPath::Avx2 => return unsafe { avx2($($arg),*) },
                    $crate::dispatch::KernelPath::Build => {}
                }
            }
            $imp($($arg),*)
        }
    };
}
pub(crate) use dispatched;
