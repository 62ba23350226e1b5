//! What an archive may make the importer do before any of its code runs:
//! bounds on unpacking (total size, entry count, compression ratio) and on
//! reading the modelDescription (size, nesting depth, attributes per element).
//! They protect the disk and memory of the machine running the master from a
//! malformed or hostile `.fmu` (a deflate bomb, millions of entries, a
//! pathological XML); they do not make loading an FMU's native code safe.

/// Limits of [`Fmu::open_with`](super::Fmu::open_with); [`Limits::default`] is
/// generous enough for real FMUs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Sum of the unpacked sizes of all entries (bytes), counted while inflating.
    pub max_unpacked_bytes: u64,
    /// Number of entries in the archive.
    pub max_entries: usize,
    /// Unpacked ÷ compressed size of one entry, checked while it inflates once
    /// past [`Limits::ratio_floor_bytes`] (small files may compress well), so a
    /// deflate bomb writes at most this ratio times its compressed size.
    pub max_compression_ratio: u64,
    /// Unpacked size from which the compression ratio is checked (bytes).
    pub ratio_floor_bytes: u64,
    /// Size of `modelDescription.xml` (bytes).
    pub max_model_description_bytes: u64,
    /// Nesting depth of XML elements in the modelDescription.
    pub max_xml_depth: usize,
    /// Attributes of one XML element.
    pub max_xml_attributes: usize,
}

impl Default for Limits {
    /// 4 GiB unpacked, 20 000 entries, ratio 200 past 16 MiB, a 64 MiB
    /// modelDescription nested at most 64 deep with at most 256 attributes an
    /// element. Real FMUs (binaries for several platforms, resources of a few
    /// hundred MB, tens of thousands of variables) stay far inside.
    fn default() -> Self {
        Limits {
            max_unpacked_bytes: 4 << 30,
            max_entries: 20_000,
            max_compression_ratio: 200,
            ratio_floor_bytes: 16 << 20,
            max_model_description_bytes: 64 << 20,
            max_xml_depth: 64,
            max_xml_attributes: 256,
        }
    }
}
