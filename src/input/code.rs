//! The diagnostic codes of design and train-preset files (documented in
//! docs/input-reference.md, "Diagnostics"). Structural problems (syntax, unknown keys, types,
//! units) have the codes of [`crate::yaml::code`].

crate::diag::codes! {
    MISSING = "trackcheck::input::missing", "a required key or section is missing";
    NON_POSITIVE = "trackcheck::input::non_positive",
        "a stiffness, mass, length, speed, count … that must be positive is not";
    LOSS_FACTOR = "trackcheck::input::loss_factor", "a loss factor outside [0, 2)";
    GEOMETRY = "trackcheck::input::geometry",
        "bays not tiling the span, slab longer than its bay, fasteners or supports outside their slab, bearings outside the girder, observed fastener outside the cell";
    WHEELS = "trackcheck::input::wheels",
        "wheel offsets unsorted, duplicated, positive, or a leading offset ≠ 0; overlapping cars or bogies";
    WAVELENGTH = "trackcheck::input::wavelength",
        "an irregularity wavelength, or a spectrum or profile band, longer than the cell";
    BAND = "trackcheck::input::band",
        "a wavelength band reversed, holding no `L/m`, or a `std-band` holding no realised order";
    SPECTRUM = "trackcheck::input::spectrum",
        "an unknown spectrum name, a band reaching outside a PSD table, or a spectrum whose variance in the `std-band` is zero or underflows";
    TABLE = "trackcheck::input::table",
        "a PSD table with fewer than two points, or points with a non-positive value or a wavenumber that does not increase (every such point)";
    PROFILE_COLUMN = "trackcheck::input::profile_column",
        "a profile file without the named column, or a line with too few fields";
    PROFILE_VALUE = "trackcheck::input::profile_value", "a profile value that is not a finite number";
    PROFILE_ORDER = "trackcheck::input::profile_order", "a profile position that does not increase";
    PROFILE_UNIT = "trackcheck::input::profile_unit",
        "a profile column unit that is not a length, or levels that look like millimetres written as metres";
    PROFILE_POINTS = "trackcheck::input::profile_points",
        "a profile with too few samples, a gap between samples too wide for the band (each such gap, at its line), shorter than one cell, or with more than 1000 cell windows";
    AMPLITUDE = "trackcheck::input::amplitude",
        "an irregularity amplitude, spectrum standard deviation, realised spectrum amplitude or detrended profile level above 1 m or not finite";
    WAVELENGTH_SNAPPED = "trackcheck::input::wavelength_snapped",
        "warning: the wavelength was snapped to `L/n`";
    HARMONIC = "trackcheck::input::harmonic",
        "a harmonic gives both or neither of `wavelength` and `order`";
    ABOVE_CUTOFF = "trackcheck::input::above_cutoff",
        "the irregularity excites frequencies above `solver.max-frequency`";
    SOLVER = "trackcheck::input::solver", "a solver setting outside its range";
    IMPLAUSIBLE = "trackcheck::input::implausible",
        "warning: a value outside the range the literature gives for it (the range and its source are cited)";
    SPEED_RANGE = "trackcheck::input::speed_range",
        "a train speed outside 0.1 to 1000 km/h (`train.speed`, a load-case file's `speeds`; `sweep --speed` and `tune --vary train.speed` report it as `trackcheck::cli::speed` and `trackcheck::cli::vary`)";
    TOO_LARGE = "trackcheck::input::too_large",
        "more than 10 000 fasteners per cell, more than 400 wheels, more than 1000 realisations, more than 100 000 irregularity orders, a harmonic order above 4 294 967 295, or a seed above 2⁶⁴ − 1";
    CONFLICT = "trackcheck::input::conflict", "two keys that exclude each other";
    VEHICLE = "trackcheck::input::vehicle",
        "a sprung vehicle with zero or negative suspension damping (unstable or never settling), or on wheels that are not a car pattern";
    AXLE_LOAD = "trackcheck::input::axle_load",
        "the consist's `axle-load` and the one the vehicle's masses imply differ by more than 1 %";
    KIND_MISMATCH = "trackcheck::input::kind_mismatch", "a section the track kind does not use";
    UNKNOWN_PRESET = "trackcheck::input::unknown_preset",
        "`extends:` or `train.preset:` names no preset of that kind";
    EXTENDS_CYCLE = "trackcheck::input::extends_cycle", "presets that extend each other in a cycle";
    PRESET = "trackcheck::input::preset",
        "a built-in preset is itself invalid (a bug; the test suite rules it out)";
    NOT_A_DESIGN = "trackcheck::input::not_a_design",
        "a train preset file given where a design is expected";
    IO = "trackcheck::input::io", "the file, or a profile file it names, cannot be read";
    NOT_A_FILE = "trackcheck::input::not_a_file",
        "an input file (design, preset, rule, load-case or profile file) is a directory, FIFO, device or socket, not a regular file";
    FILE_TOO_LARGE = "trackcheck::input::file_too_large",
        "an input file is larger than its limit (8 MiB for a YAML file, 256 MiB for a profile file)";
    NOT_TEXT = "trackcheck::input::not_text",
        "an input file is not UTF-8 text (the first invalid byte is named by offset, line and column)";
    TEXT = "trackcheck::input::text",
        "an empty design name, or a control character (NUL, BEL, ESC, …) or a character that reorders or hides text (U+202E, U+200B, …) in a name or text field of a design, load-case or rule file";
    INVALID = "trackcheck::input::invalid",
        "the summary of a file with at least one error (the problems follow it)";
}
