//! Fallible allocation for the arrays whose size a scene decides: a mesh's triangles, the
//! objects, their bounds and the acceleration structures built over them.
//!
//! A `Vec` that cannot grow aborts the process. For these arrays the size comes from the
//! user's files, so running out of memory is bad input like any other: the builders reserve
//! through these helpers and return [`OutOfMemory`], which the loader turns into an error
//! that names the scene and what could not be made.

use std::fmt;

/// A large allocation failed: what it was for, and the bytes it asked for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("not enough memory for {what} (a request for {} failed)", crate::limits::fmt_bytes(*bytes as u128))]
pub struct OutOfMemory {
    /// What the memory was for, as words ("the wide BVH's nodes").
    pub what: Needed,
    /// The bytes asked for (the size of the request that failed, not the total).
    pub bytes: usize,
}

/// What a failed allocation was for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needed {
    /// The objects' bounding boxes.
    Bounds,
    /// A list of object indices with boxes, as a hierarchy's build sorts them.
    BuildList,
    /// Nodes of a hierarchy.
    Nodes,
    /// A structure's object indices in leaf or cell order.
    Order,
    /// The cells of a uniform grid and their lists.
    Cells,
    /// The boxes of the boxes-first list.
    Boxes,
    /// A mesh's triangles.
    Triangles,
    /// The scene's objects.
    Objects,
    /// A scene file's list of objects or lights, as it is read.
    ReadList,
    /// The text of an OBJ file.
    MeshText,
    /// What the OBJ reader makes of a file's text as it parses it.
    MeshParse,
    /// An environment map's texels.
    Texels,
    /// An image decoder's own buffers.
    Decoder,
    /// A frame of an animated GIF, as it is quantised and compressed.
    GifFrame,
    /// A PNG as it is encoded.
    PngEncoder,
    /// A heatmap's values, as its scale is found and its colours drawn.
    Heatmap,
}

impl fmt::Display for Needed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Needed::Bounds => "the objects' bounding boxes",
            Needed::BuildList => "the list a hierarchy is built from",
            Needed::Nodes => "the nodes of a hierarchy",
            Needed::Order => "the object order of an acceleration structure",
            Needed::Cells => "the cells of a uniform grid",
            Needed::Boxes => "the list of bounding boxes",
            Needed::Triangles => "the mesh's triangles",
            Needed::Objects => "the scene's objects",
            Needed::ReadList => "its entries as they are read",
            Needed::MeshText => "the text of the OBJ file",
            Needed::MeshParse => "the OBJ reader's arrays",
            Needed::Texels => "the map's texels",
            Needed::Decoder => "the image decoder's buffers",
            Needed::GifFrame => "a frame of the GIF",
            Needed::PngEncoder => "the PNG's encoding",
            Needed::Heatmap => "the heatmap's values",
        })
    }
}

/// The bytes `n` values of `T` take (saturating: a count too large for memory still reads as
/// too large).
fn bytes_of<T>(n: usize) -> usize {
    n.saturating_mul(size_of::<T>())
}

/// An empty `Vec` with room for exactly `n` values, or [`OutOfMemory`].
pub fn vec_with_capacity<T>(n: usize, what: Needed) -> Result<Vec<T>, OutOfMemory> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| OutOfMemory { what, bytes: bytes_of::<T>(n) })?;
    Ok(v)
}

/// `n` copies of `value`, or [`OutOfMemory`].
pub fn vec_filled<T: Clone>(n: usize, value: T, what: Needed) -> Result<Vec<T>, OutOfMemory> {
    let mut v = vec_with_capacity(n, what)?;
    v.resize(n, value);
    Ok(v)
}

/// Room for `additional` more values in `v` (growing as `Vec` does, by doubling), or
/// [`OutOfMemory`].
pub fn reserve<T>(v: &mut Vec<T>, additional: usize, what: Needed) -> Result<(), OutOfMemory> {
    v.try_reserve(additional).map_err(|_| OutOfMemory {
        what,
        bytes: bytes_of::<T>(v.len().saturating_add(additional).max(v.capacity().saturating_mul(2))),
    })
}

/// Room for exactly `additional` more values in `v`, or [`OutOfMemory`].
pub fn reserve_exact<T>(v: &mut Vec<T>, additional: usize, what: Needed) -> Result<(), OutOfMemory> {
    v.try_reserve_exact(additional)
        .map_err(|_| OutOfMemory { what, bytes: bytes_of::<T>(v.len().saturating_add(additional)) })
}

/// Pushes `value`, growing `v` fallibly.
pub fn push<T>(v: &mut Vec<T>, value: T, what: Needed) -> Result<(), OutOfMemory> {
    reserve(v, 1, what)?;
    v.push(value);
    Ok(())
}

/// Whether `bytes` can be had now: they are reserved and given back at once. For code that
/// allocates out of reach (another crate's decoder), which would abort where they do not
/// fit; a limit on the address space, or a system that does not overcommit, then refuses
/// this request first.
pub fn room_for(bytes: usize, what: Needed) -> Result<(), OutOfMemory> {
    vec_with_capacity::<u8>(bytes, what).map(drop)
}

/// A copy of `values`, or [`OutOfMemory`].
pub fn copied<T: Clone>(values: &[T], what: Needed) -> Result<Vec<T>, OutOfMemory> {
    let mut v = vec_with_capacity(values.len(), what)?;
    v.extend_from_slice(values);
    Ok(v)
}

impl OutOfMemory {
    /// Aborts as a `Vec` does when it cannot grow: for the callers that chose the
    /// infallible form of a build.
    pub fn abort(&self) -> ! {
        let layout = std::alloc::Layout::from_size_align(self.bytes.max(1), 8)
            .unwrap_or(std::alloc::Layout::new::<u64>());
        std::alloc::handle_alloc_error(layout)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_larger_than_memory_is_an_error_naming_its_size() {
        // 2^60 bytes exceed any machine's address space: the request fails, it does not abort.
        let e = vec_with_capacity::<u64>(1 << 57, Needed::Nodes).unwrap_err();
        assert_eq!(e.bytes, 1 << 60);
        assert_eq!(e.what, Needed::Nodes);
        let words = e.to_string();
        assert!(
            words.starts_with("not enough memory for the nodes of a hierarchy (a request for "),
            "{words}"
        );
        // A count whose bytes overflow `usize` is refused too, and reads as the largest size.
        let e = vec_filled(usize::MAX, 0u32, Needed::Cells).unwrap_err();
        assert_eq!(e.bytes, usize::MAX);
        let mut v = vec![1u8];
        let e = reserve(&mut v, usize::MAX, Needed::Order).unwrap_err();
        assert_eq!(e.bytes, usize::MAX);
        assert_eq!(v, [1], "a failed reserve leaves the values alone");
    }

    #[test]
    fn requests_that_fit_give_what_was_asked() {
        let v = vec_filled(5, 7u16, Needed::Cells).unwrap();
        assert_eq!(v, [7; 5]);
        let mut w: Vec<u16> = vec_with_capacity(3, Needed::Order).unwrap();
        assert!(w.capacity() >= 3 && w.is_empty());
        push(&mut w, 9, Needed::Order).unwrap();
        assert_eq!(copied(&w, Needed::Order).unwrap(), [9]);
    }
}
