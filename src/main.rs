//! The `gallop` binary: parses arguments and hands over to [`gallop::cli`].

use clap::Parser;
use std::alloc::{GlobalAlloc, Layout, System};

fn main() -> std::process::ExitCode {
    restore_default_sigpipe();
    huge_page_heap();
    gallop::cli::run(gallop::cli::Cli::parse())
}

/// Rust ignores SIGPIPE, so `gallop modes CASE | head` would panic in
/// `println!` once `head` exits; with the default action the process ends
/// quietly, as other command-line tools do.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; it only
    // resets one signal's disposition to the system default.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Bytes of heap put on transparent huge pages at start.
#[cfg(target_os = "linux")]
const HUGE_HEAP: usize = 64 << 20;

/// Puts the first [`HUGE_HEAP`] bytes of the heap on transparent huge pages
/// (2 MB) and keeps blocks up to 32 MB on that heap. Every page a process
/// touches first costs a fault, about 2 µs on a virtual machine: `gallop
/// modes` of a 4,000-DOF section touched about 12 MB in 3,000 faults, a
/// fifth of its run (benches/README.md, "`gallop modes`: huge pages"). Memory is still taken
/// only as it is touched, 2 MB at a time; where the kernel gives no huge
/// pages (`transparent_hugepage` set to `never`) nothing changes.
fn huge_page_heap() {
    #[cfg(target_os = "linux")]
    // SAFETY: called in main before any thread exists; mallopt only sets
    // malloc's thresholds, the block is freed at once, and madvise is given
    // a page-aligned range inside the heap that sbrk(0) reports as mapped.
    unsafe {
        const HUGE_PAGE: usize = 2 << 20;
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 2 * HUGE_HEAP as libc::c_int);
        libc::mallopt(libc::M_TOP_PAD, HUGE_HEAP as libc::c_int);
        // A block larger than what is left makes malloc extend the heap by
        // the pad.
        let block = libc::malloc(HUGE_PAGE);
        if block.is_null() {
            return;
        }
        let end = libc::sbrk(0) as usize;
        let start = (block as usize).next_multiple_of(HUGE_PAGE);
        let end = end - end % HUGE_PAGE;
        if end <= start {
            libc::free(block);
            return;
        }
        libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        libc::free(block);
        // The heap below the first huge page is held by a block never
        // touched (nor freed), so that what the solver allocates next
        // starts on huge pages.
        let below = start - block as usize;
        if below > 64 {
            libc::malloc(below - 64);
        }
    }
}

/// The system allocator, with large blocks advised onto transparent huge
/// pages (those beyond the heap of [`huge_page_heap`], e.g. faer's
/// thread-local packing buffer of its matrix product, 64 MB of which a
/// modal solve touches 2 MB).
struct Allocator;

#[global_allocator]
static ALLOCATOR: Allocator = Allocator;

/// Blocks of at least this many bytes are advised onto huge pages.
const LARGE_BLOCK: usize = 4 << 20;

/// Advises the whole 2 MB pages inside the block at `p` of `size` bytes
/// onto huge pages; returns `p`.
fn advise_huge(p: *mut u8, size: usize) -> *mut u8 {
    #[cfg(target_os = "linux")]
    if size >= LARGE_BLOCK && !p.is_null() {
        const HUGE_PAGE: usize = 2 << 20;
        let start = (p as usize).next_multiple_of(HUGE_PAGE);
        let end = (p as usize + size) / HUGE_PAGE * HUGE_PAGE;
        if end > start {
            // SAFETY: the range lies inside the block just allocated;
            // the advice changes no contents and may be refused.
            unsafe { libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE) };
        }
    }
    p
}

// SAFETY: every call is passed to `System` unchanged; `advise_huge` only
// advises the kernel about the block returned.
unsafe impl GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        advise_huge(System.alloc(layout), layout.size())
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        advise_huge(System.alloc_zeroed(layout), layout.size())
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        advise_huge(System.realloc(ptr, layout, new_size), new_size)
    }
}
