//! [`fmu_variables!`](crate::fmu_variables): one declaration per exported
//! variable. Each declaration names the value-reference constant, the
//! variable's table entry (the [`Variable`](crate::Variable) builder: name,
//! description, causality, unit, start, bounds, dependencies) and the model
//! field or accessor it reads and writes. From that the macro generates the
//! value-reference constants, the static table the modelDescription is
//! written from, and the [`Variables`](crate::model::Variables) impl the
//! export layer dispatches get/set/check through. Adding a variable is one
//! declaration; nothing depends on the order of value references.
//!
//! ```ignore
//! fmi2::fmu_variables! {
//!     static VARIABLES for MyShip, |m, v|;
//!     TIME = 0: time;
//!     RUDDER = 1: real("rudder_command", "Commanded rudder angle").input().unit(units::RAD).start(0.0)
//!         => field(m.rudder);
//!     HEADING = 2: real("heading", "Heading").output().unit(units::RAD).initially_depends_on(&[])
//!         => get(m.heading);
//!     GAIN = 3: real("K", "Rudder gain").parameter().start(DEFAULT.k)
//!         => field(m.k), check(if v == 0.0 { Err("K must not be zero".into()) } else { Ok(()) });
//! }
//! ```
//!
//! Accessors, in this order, each optional except that every readable
//! variable needs `field` or `get`:
//! - `field(place)`: read and written as the place expression `place`;
//! - `get(expr)`: read-only (or with `set`), `m` is `&mut Self`;
//! - `set(statement)`: how a checked value `v` is stored;
//! - `check(expr)`: a `Result<(), String>` about `v` (with `m` as `&Self`)
//!   beyond what the table's bounds say, run before the value is stored.
//!
//! Header options after the binding names, in this order:
//! `validate(expr)` — after any parameter is set on a copy of the model, this
//! `Result<(), String>` must hold (joint constraints between parameters);
//! `on_set(statement)` — run after every stored value (e.g. to drop a cache);
//! `on_parameter_set(statement)` — run after a parameter is stored (e.g. to
//! rebuild what is derived from the parameters).

/// Declares the variables of a model; see the [module documentation](crate::declare).
#[macro_export]
macro_rules! fmu_variables {
    (
        $vis:vis static $table:ident for $model:ty, |$m:ident, $v:ident|
        $(, validate($($validate:tt)*))? $(, on_set($($on_set:tt)*))?
        $(, on_parameter_set($($on_param:tt)*))? ;
        $($decl:tt)*
    ) => {
        $crate::fmu_variables!(@norm
            [$vis, $table, $model, $m, $v, [$($($validate)*)?], [[$($($on_set)*)?] [$($($on_param)*)?]]]
            [] $($decl)*);
    };

    // ---- normalize every declaration to (CONST, vr, type, {table entry}, [accessors]) ----
    (@norm $head:tt [$($done:tt)*]) => {
        $crate::fmu_variables!(@emit $head $($done)*);
    };
    (@norm $head:tt [$($done:tt)*] $c:ident = $vr:literal : time; $($rest:tt)*) => {
        $crate::fmu_variables!(@norm $head [$($done)* ($c, $vr, time, { $crate::Variable::time($c) }, [])] $($rest)*);
    };
    (@norm $head:tt [$($done:tt)*] $c:ident = $vr:literal : $ty:ident via $ctor:ident ($name:expr, $($args:tt)*)
        $(.$meth:ident($($margs:tt)*))* => $($acc:ident($($body:tt)*)),+ ; $($rest:tt)*) => {
        $crate::fmu_variables!(@norm $head [$($done)*
            ($c, $vr, $ty, { $ctor($name, $c, $($args)*) $(.$meth($($margs)*))* }, [$($acc($($body)*))+])
        ] $($rest)*);
    };
    (@norm $head:tt [$($done:tt)*] $c:ident = $vr:literal : $ty:ident ($name:expr, $desc:expr $(,)?)
        $(.$meth:ident($($margs:tt)*))* => $($acc:ident($($body:tt)*)),+ ; $($rest:tt)*) => {
        $crate::fmu_variables!(@norm $head [$($done)*
            ($c, $vr, $ty, { $crate::Variable::$ty($name, $c, $desc) $(.$meth($($margs)*))* }, [$($acc($($body)*))+])
        ] $($rest)*);
    };

    // ---- everything from the normalized list ----
    (@emit [$vis:vis, $table:ident, $model:ty, $m:ident, $v:ident, $validate:tt, $on_set:tt]
        $(($c:ident, $vr:literal, $ty:ident, { $var:expr }, [$($acc:tt)*]))*) => {
        $(
            #[allow(dead_code)]
            const $c: u32 = $vr;
        )*
        $vis static $table: [$crate::Variable; [$($vr),*].len()] = [$($var),*];

        impl $crate::model::Variables for $model {
            #[allow(unused_variables, clippy::needless_return)]
            fn has_check(base: $crate::model::BaseType, vr: u32) -> bool {
                $({
                    const VAR: $crate::Variable = $var;
                    if vr == $c && base == VAR.base_type() {
                        return $crate::__fmu_has_check!($($acc)*)
                            || ($crate::__fmu_has_validate!($validate)
                                && matches!(VAR.causality, $crate::Causality::Parameter));
                    }
                })*
                true
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn check_real(&self, vr: u32, value: f64) -> Result<(), String> {
                let $v = value;
                $($crate::__fmu_if_type!(real, $ty, {
                    if vr == $c {
                        {
                            let $m = self;
                            $crate::__fmu_checker!($($acc)*);
                        }
                        const VAR: $crate::Variable = $var;
                        $crate::__fmu_validate!(VAR, self, vr, $m, $v, set_real, $validate);
                        return Ok(());
                    }
                });)*
                Ok(())
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn check_integer(&self, vr: u32, value: i32) -> Result<(), String> {
                let $v = value;
                $($crate::__fmu_if_type!(integer, $ty, {
                    if vr == $c {
                        {
                            let $m = self;
                            $crate::__fmu_checker!($($acc)*);
                        }
                        const VAR: $crate::Variable = $var;
                        $crate::__fmu_validate!(VAR, self, vr, $m, $v, set_integer, $validate);
                        return Ok(());
                    }
                });)*
                Ok(())
            }
            #[allow(unused_variables, clippy::needless_return)]
            // Inlined into each get/set path of both versions: a call per
            // value would cost more than the dispatch itself.
            #[inline(always)]
            fn set_real(&mut self, vr: u32, value: f64) {
                let $v = value;
                let $m = self;
                $($crate::__fmu_if_type!(real, $ty, {
                    $crate::__fmu_setter!($c, vr, $v, $on_set, { $var }, $($acc)*);
                });)*
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn set_integer(&mut self, vr: u32, value: i32) {
                let $v = value;
                let $m = self;
                $($crate::__fmu_if_type!(integer, $ty, {
                    $crate::__fmu_setter!($c, vr, $v, $on_set, { $var }, $($acc)*);
                });)*
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn set_boolean(&mut self, vr: u32, value: bool) {
                let $v = value;
                let $m = self;
                $($crate::__fmu_if_type!(boolean, $ty, {
                    $crate::__fmu_setter!($c, vr, $v, $on_set, { $var }, $($acc)*);
                });)*
            }
            #[allow(unused_variables, clippy::needless_return)]
            // Inlined into each get/set path of both versions: a call per
            // value would cost more than the dispatch itself.
            #[inline(always)]
            fn get_real(&mut self, vr: u32) -> f64 {
                let $m = self;
                $($crate::__fmu_if_type!(real, $ty, { $crate::__fmu_getter!($c, vr, $($acc)*); });)*
                f64::NAN
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn get_integer(&mut self, vr: u32) -> i32 {
                let $m = self;
                $($crate::__fmu_if_type!(integer, $ty, { $crate::__fmu_getter!($c, vr, $($acc)*); });)*
                0
            }
            #[allow(unused_variables, clippy::needless_return)]
            fn get_boolean(&mut self, vr: u32) -> bool {
                let $m = self;
                $($crate::__fmu_if_type!(boolean, $ty, { $crate::__fmu_getter!($c, vr, $($acc)*); });)*
                false
            }
        }
    };
}

/// Expands the block only when the declared kind is the wanted base type.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_if_type {
    (real, real, { $($t:tt)* }) => { $($t)* };
    (integer, integer, { $($t:tt)* }) => { $($t)* };
    (boolean, boolean, { $($t:tt)* }) => { $($t)* };
    ($want:ident, $have:ident, { $($t:tt)* }) => {};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_getter {
    ($c:ident, $vr:ident, field($($place:tt)*) $($rest:tt)*) => {
        if $vr == $c {
            return $($place)*;
        }
    };
    ($c:ident, $vr:ident, get($($e:tt)*) $($rest:tt)*) => {
        if $vr == $c {
            return $($e)*;
        }
    };
    ($c:ident, $vr:ident, $other:ident($($x:tt)*) $($rest:tt)*) => {
        $crate::__fmu_getter!($c, $vr, $($rest)*);
    };
    ($c:ident, $vr:ident, ) => {
        compile_error!(concat!("variable ", stringify!($c), " has neither field(...) nor get(...)"));
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_setter {
    (@emit $c:ident, $vr:ident, [[$($on_set:tt)*] [$($on_param:tt)*]], { $var:expr }, { $($store:tt)* }) => {
        if $vr == $c {
            { $($store)* }
            { $($on_set)* }
            const VAR: $crate::Variable = $var;
            if matches!(VAR.causality, $crate::Causality::Parameter) {
                $($on_param)*
            }
            return;
        }
    };
    ($c:ident, $vr:ident, $v:ident, $hooks:tt, { $var:expr }, field($($place:tt)*) $($rest:tt)*) => {
        $crate::__fmu_setter!(@emit $c, $vr, $hooks, { $var }, { $($place)* = $v });
    };
    ($c:ident, $vr:ident, $v:ident, $hooks:tt, { $var:expr }, set($($s:tt)*) $($rest:tt)*) => {
        $crate::__fmu_setter!(@emit $c, $vr, $hooks, { $var }, { $($s)* });
    };
    ($c:ident, $vr:ident, $v:ident, $hooks:tt, { $var:expr }, $other:ident($($x:tt)*) $($rest:tt)*) => {
        $crate::__fmu_setter!($c, $vr, $v, $hooks, { $var }, $($rest)*);
    };
    // Read-only: the layer refuses sets of outputs and locals by causality.
    ($c:ident, $vr:ident, $v:ident, $hooks:tt, { $var:expr }, ) => {};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_has_check {
    (check($($e:tt)*) $($rest:tt)*) => {
        true
    };
    ($other:ident($($x:tt)*) $($rest:tt)*) => {
        $crate::__fmu_has_check!($($rest)*)
    };
    () => {
        false
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_has_validate {
    ([]) => {
        false
    };
    ([$($validate:tt)+]) => {
        true
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_checker {
    (check($($e:tt)*) $($rest:tt)*) => {
        let checked: Result<(), String> = $($e)*;
        checked?;
    };
    ($other:ident($($x:tt)*) $($rest:tt)*) => {
        $crate::__fmu_checker!($($rest)*);
    };
    () => {};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmu_validate {
    ($var:ident, $s:ident, $vr:ident, $m:ident, $v:ident, $setter:ident, []) => {};
    ($var:ident, $s:ident, $vr:ident, $m:ident, $v:ident, $setter:ident, [$($validate:tt)+]) => {
        if matches!($var.causality, $crate::Causality::Parameter) {
            let mut copy = $s.clone();
            $crate::model::Variables::$setter(&mut copy, $vr, $v);
            let $m = &copy;
            let joint: Result<(), String> = $($validate)+;
            joint?;
        }
    };
}
