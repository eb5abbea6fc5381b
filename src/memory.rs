//! The engine's large tables (disk records, plans, cells, calendar) on transparent huge pages
//! where the kernel offers them on request: an event touches a few records at random places,
//! and with 4 KiB pages nearly every such touch of a table of 10⁵–10⁶ disks also misses the TLB.

/// Smallest huge page (x86_64 and aarch64 with 4 KiB base pages): tables smaller than this
/// gain nothing from the request.
const HUGE_PAGE: usize = 2 << 20;

/// A vector of `len` copies of `value`, its buffer marked for huge pages before it is first
/// written (so that the kernel backs it with them as it faults in). Only a hint: where the
/// kernel declines, the vector is an ordinary one.
pub fn huge_vec<T: Clone>(len: usize, value: T) -> Vec<T> {
    let mut table = Vec::with_capacity(len);
    advise_huge_pages(table.spare_capacity_mut());
    table.resize(len, value);
    table
}

/// An empty vector with room for `capacity` elements, marked as [`huge_vec`]'s is.
pub fn huge_vec_with_capacity<T>(capacity: usize) -> Vec<T> {
    let mut table = Vec::with_capacity(capacity);
    advise_huge_pages(table.spare_capacity_mut());
    table
}

/// Asks the kernel to back the whole huge pages inside `region` with huge pages.
fn advise_huge_pages<T>(region: &mut [std::mem::MaybeUninit<T>]) {
    let (start, bytes) = (region.as_mut_ptr() as usize, std::mem::size_of_val(region));
    let first = start.next_multiple_of(HUGE_PAGE);
    let end = (start + bytes) / HUGE_PAGE * HUGE_PAGE;
    if end <= first {
        return;
    }
    #[cfg(target_os = "linux")]
    {
        use rustix::mm::{Advice, madvise};
        // SAFETY: [first, end) lies inside `region`, memory this process owns; the advice changes
        // how pages are backed, never their contents. A refusal (no THP support) is harmless.
        let _ = unsafe { madvise(first as *mut std::ffi::c_void, end - first, Advice::LinuxHugepage) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_vectors_hold_what_was_asked() {
        let table = huge_vec(3 << 20, 7u8);
        assert_eq!(table.len(), 3 << 20);
        assert!(table.iter().all(|&x| x == 7));
        let empty: Vec<u64> = huge_vec_with_capacity(1 << 20);
        assert!(empty.is_empty() && empty.capacity() >= 1 << 20);
        assert_eq!(huge_vec(5, 1.5f64), vec![1.5; 5]);
    }
}
