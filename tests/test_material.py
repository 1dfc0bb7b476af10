"""Material: validation, RGB coefficients, per-point expansion and the vtkProperty round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest
import pyvista as pv
import vtk

import shadekit as sk


# -- validation -------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ambient", "diffuse", "specular"])
@pytest.mark.parametrize(
    "bad", [-0.1, math.nan, math.inf, (0.1, -0.2, 0.3), (0.1, 0.2), [[0.1, 0.2, 0.3]], "a", None, True]
)
def test_bad_coefficient_is_refused_with_its_value(name, bad):
    with pytest.raises(
        sk.ValidationError, match=rf"Material {name} must be a finite value >= 0 \(a scalar or an RGB triple\), got"
    ):
        sk.Material(**{name: bad})


@pytest.mark.parametrize("bad", [0, -1, 0.0, math.nan, math.inf, "x", None, (1, 2, 3), True])
def test_bad_specular_power_is_refused(bad):
    with pytest.raises(sk.ValidationError, match="Material specular_power must be a finite number > 0, got"):
        sk.Material(specular_power=bad)


@pytest.mark.parametrize("name", ["color", "specular_color", "ambient_color"])
@pytest.mark.parametrize("bad", ["notacolour", "#zzz", (1, 2), (0.1, 0.2, 0.3, 1.0), math.nan, (0, math.nan, 0), 5])
def test_bad_colour_is_refused(name, bad):
    with pytest.raises(
        sk.ValidationError, match=rf"Material {name} must be an RGB triple of floats in \[0, 1\] or a colour name"
    ):
        sk.Material(**{name: bad})


def test_colour_out_of_range_names_the_range_and_hints_at_255():
    with pytest.raises(
        sk.ValidationError,
        match=r"Material color must be an RGB triple with values in \[0, 1\] \(divide 0-255 values by 255\), got \(255, 0, 0\)",
    ):
        sk.Material(color=(255, 0, 0))
    with pytest.raises(sk.ValidationError, match=r"values in \[0, 1\], got \(-0.5, 0, 0\)"):
        sk.Material(color=(-0.5, 0, 0))


def test_validation_errors_are_shadekit_and_value_errors():
    with pytest.raises(sk.ShadekitError):
        sk.Material(diffuse=-1)
    with pytest.raises(ValueError):
        sk.Material(diffuse=-1)


def test_colours_accept_names_hex_and_pyvista_colors():
    m = sk.Material(color="red", specular_color="#0000ff", ambient_color=pv.Color("lime"))
    assert m.color == (1.0, 0.0, 0.0)
    assert m.specular_color == (0.0, 0.0, 1.0)
    assert m.ambient_color == (0.0, 1.0, 0.0)


def test_values_are_stored_as_floats_and_tuples():
    m = sk.Material(color=np.array([0, 1, 0]), ambient=np.float32(0.25), diffuse=[1, 0.5, 0], specular_power=7)
    assert m.color == (0.0, 1.0, 0.0) and isinstance(m.color, tuple)
    assert m.ambient == 0.25 and type(m.ambient) is float
    assert m.diffuse == (1.0, 0.5, 0.0)
    assert m.specular_power == 7.0 and type(m.specular_power) is float


def test_material_is_immutable():
    m = sk.Material()
    with pytest.raises(AttributeError):
        m.diffuse = 0.5  # type: ignore[misc]


# -- meaning of the values ------------------------------------------------------------------
def test_ambient_color_defaults_to_color_and_equal_value_means_none():
    m = sk.Material(color=(0.2, 0.4, 0.6))
    assert m.ambient_color is None
    assert m.effective_ambient_color == (0.2, 0.4, 0.6)
    assert sk.Material(color=(0.2, 0.4, 0.6), ambient_color=(0.2, 0.4, 0.6)) == m
    other = sk.Material(color=(0.2, 0.4, 0.6), ambient_color=(1, 0, 0))
    assert other.effective_ambient_color == (1.0, 0.0, 0.0)


def test_per_point_holds_coefficient_times_colour():
    m = sk.Material(
        color=(1.0, 0.5, 0.25),
        ambient=0.1,
        diffuse=0.8,
        specular=0.5,
        specular_color=(0.0, 1.0, 0.5),
        specular_power=12,
        ambient_color=(0.5, 0.5, 1.0),
    )
    pm = m.per_point()
    np.testing.assert_array_equal(pm.ambient, [[0.05, 0.05, 0.1]])
    np.testing.assert_array_equal(pm.diffuse, [[0.8, 0.4, 0.2]])
    np.testing.assert_array_equal(pm.specular, [[0.0, 0.5, 0.25]])
    np.testing.assert_array_equal(pm.specular_power, [12.0])


def test_rgb_coefficients_multiply_per_channel():
    # "may use different coefficients for RGB components"
    m = sk.Material(color=(0.5, 0.5, 0.5), ambient=(0.2, 0.0, 0.4), diffuse=(1.0, 0.5, 0.0), specular=(0, 0, 1))
    pm = m.per_point()
    np.testing.assert_array_equal(pm.ambient, [[0.1, 0.0, 0.2]])
    np.testing.assert_array_equal(pm.diffuse, [[0.5, 0.25, 0.0]])
    np.testing.assert_array_equal(pm.specular, [[0.0, 0.0, 1.0]])


def test_per_point_colours_replace_diffuse_and_ambient_colour_not_specular():
    colors = np.array([[1.0, 0.0, 0.0], [0.0, 0.5, 1.0]])
    m = sk.Material(color=(1, 1, 1), ambient=0.5, diffuse=(1.0, 0.5, 0.25), specular=0.5, specular_color=(0, 1, 0))
    pm = m.per_point(2, colors)
    np.testing.assert_array_equal(pm.ambient, [[0.5, 0, 0], [0, 0.25, 0.5]])
    np.testing.assert_array_equal(pm.diffuse, [[1.0, 0, 0], [0, 0.25, 0.25]])
    np.testing.assert_array_equal(pm.specular, [[0, 0.5, 0]])


@pytest.mark.parametrize(
    "colors, match",
    [
        (np.ones((3, 3)), r"per-point colors must have shape \(2, 3\), got shape \(3, 3\)"),
        (np.full((2, 3), np.nan), "per-point colors must be finite"),
        (np.full((2, 3), 2.0), r"per-point colors must be RGB values in \[0, 1\], got values in \[2, 2\]"),
    ],
)
def test_per_point_colours_are_validated(colors, match):
    with pytest.raises(sk.ValidationError, match=match):
        sk.Material().per_point(2, colors)


# -- VTK round trips ------------------------------------------------------------------------
ROUND_TRIP = [
    sk.Material(),
    sk.Material(color="tomato", ambient=0.1, specular=0.5, specular_power=20),
    sk.Material(
        color=(0.1, 0.2, 0.3),
        ambient=0.3,
        diffuse=0.7,
        specular=1.0,
        specular_color=(0.9, 0.8, 0.1),
        specular_power=128,
        ambient_color=(0.3, 0.2, 0.1),
    ),
    sk.Material(color=(1 / 3, 2 / 3, 0.1), ambient=1 / 7, diffuse=0.0, specular=0.123456789, specular_power=0.5),
]


@pytest.mark.parametrize("m", ROUND_TRIP)
def test_scalar_material_round_trips_through_vtk_exactly(m):
    prop = m.to_vtk()
    assert isinstance(prop, vtk.vtkProperty)
    assert sk.Material.from_vtk(prop) == m
    assert prop.GetDiffuseColor() == m.color
    assert prop.GetAmbientColor() == m.effective_ambient_color
    assert prop.GetSpecularColor() == m.specular_color
    assert (prop.GetAmbient(), prop.GetDiffuse(), prop.GetSpecular(), prop.GetSpecularPower()) == (
        m.ambient,
        m.diffuse,
        m.specular,
        m.specular_power,
    )


def test_rgb_coefficients_fold_into_vtk_colours_with_exact_products():
    m = sk.Material(
        color=(0.3, 0.7, 0.9),
        ambient=(0.1, 0.3, 0.7),
        diffuse=(0.9, 1 / 3, 0.0),
        specular=(0.2, 0.4, 0.6),
        specular_color=(0.7, 0.11, 0.13),
        ambient_color=None,
    )
    prop = m.to_vtk()
    assert (prop.GetAmbient(), prop.GetDiffuse(), prop.GetSpecular()) == (1.0, 1.0, 1.0)
    # VTK's shader multiplies coefficient x colour: these products are bit-for-bit k * c.
    for k, c, vtk_k, vtk_c in [
        (m.ambient, m.effective_ambient_color, prop.GetAmbient(), prop.GetAmbientColor()),
        (m.diffuse, m.color, prop.GetDiffuse(), prop.GetDiffuseColor()),
        (m.specular, m.specular_color, prop.GetSpecular(), prop.GetSpecularColor()),
    ]:
        assert [vtk_k * x for x in vtk_c] == [ki * ci for ki, ci in zip(k, c)]
    back = sk.Material.from_vtk(prop)
    assert back != m  # a different Material (coefficients 1, folded colours) ...
    for mine, theirs in zip(m.per_point(), back.per_point()):  # ... with the very same products
        np.testing.assert_array_equal(mine, theirs)


def test_mixed_scalar_and_rgb_coefficients_keep_the_ambient_colour():
    m = sk.Material(color=(0.5, 0.25, 1.0), ambient=0.5, diffuse=(1.0, 0.0, 0.5))
    back = sk.Material.from_vtk(m.to_vtk())
    assert back.ambient == 0.5 and back.effective_ambient_color == (0.5, 0.25, 1.0)
    assert back.color == (0.5, 0.0, 0.5) and back.diffuse == 1.0
    for mine, theirs in zip(m.per_point(), back.per_point()):
        np.testing.assert_array_equal(mine, theirs)


def test_vtk_clamps_are_refused_not_applied():
    # vtkProperty itself clamps: show it, so the refusal below is justified.
    prop = vtk.vtkProperty()
    prop.SetSpecular(1.5)
    prop.SetSpecularPower(500)
    assert (prop.GetSpecular(), prop.GetSpecularPower()) == (1.0, 128.0)
    with pytest.raises(
        sk.ValidationError, match=r"Material specular=1.5 cannot go to VTK: vtkProperty clamps coefficients to \[0, 1\]"
    ):
        sk.Material(specular=1.5).to_vtk()
    with pytest.raises(sk.ValidationError, match=r"Material diffuse=\(1.0, 2.0, 0.0\) cannot go to VTK"):
        sk.Material(diffuse=(1, 2, 0)).to_vtk()
    with pytest.raises(
        sk.ValidationError, match=r"specular_power=500.0 cannot go to VTK: vtkProperty clamps it to \[0, 128\]"
    ):
        sk.Material(specular_power=500).to_vtk()
    # shadekit itself accepts them (the lecture's model has no upper limit)
    assert sk.Material(specular=1.5, specular_power=500).per_point().specular.tolist() == [[1.5, 1.5, 1.5]]


def test_from_vtk_defaults_of_a_fresh_vtk_property():
    m = sk.Material.from_vtk(vtk.vtkProperty())
    assert m == sk.Material()  # shadekit's defaults are VTK's


def test_from_vtk_refuses_what_is_not_a_phong_property():
    with pytest.raises(sk.ValidationError, match="needs a vtkProperty or pyvista.Property, got dict"):
        sk.Material.from_vtk({})
    prop = vtk.vtkProperty()
    prop.SetInterpolationToPBR()
    with pytest.raises(sk.ValidationError, match="PBR"):
        sk.Material.from_vtk(prop)
    prop = vtk.vtkProperty()
    prop.SetSpecularPower(0.0)
    with pytest.raises(sk.ValidationError, match="specular_power must be a finite number > 0, got 0.0"):
        sk.Material.from_vtk(prop)


def test_from_a_pyvista_add_mesh_property(make_plotter):
    pl = make_plotter()
    actor = pl.add_mesh(pv.Sphere(), color="red", ambient=0.2, diffuse=0.7, specular=0.5, specular_power=20)
    m = sk.Material.from_vtk(actor.prop)
    # add_mesh(color=...) calls vtkProperty.SetColor: ambient, diffuse *and* specular colour become red
    assert m == sk.Material(
        color=(1, 0, 0), ambient=0.2, diffuse=0.7, specular=0.5, specular_power=20, specular_color=(1, 0, 0)
    )
    # add_mesh has no specular_color keyword; pyvista.Property.specular_color sets only that one
    actor.prop.specular_color = "blue"
    m = sk.Material.from_vtk(actor.prop)
    assert m.specular_color == (0.0, 0.0, 1.0) and m.color == (1.0, 0.0, 0.0) and m.ambient_color is None


def test_from_pyvista_default_add_mesh(make_plotter):
    pl = make_plotter()
    actor = pl.add_mesh(pv.Sphere())
    m = sk.Material.from_vtk(actor.prop)
    theme = pv.Color(pv.global_theme.color).float_rgb
    # PyVista's defaults: theme colour everywhere, specular_power 100, ambient 0, diffuse 1, specular 0
    assert m == sk.Material(color=theme, specular_color=theme, specular_power=100.0)


def test_to_vtk_property_set_on_a_pyvista_actor(make_plotter):
    m = sk.Material(color=(0.2, 0.4, 0.6), ambient=0.3, specular=0.4, specular_power=30)
    pl = make_plotter(window_size=(32, 32))
    actor = pl.add_mesh(pv.Sphere())
    actor.SetProperty(m.to_vtk())
    pl.screenshot()
    assert sk.Material.from_vtk(actor.prop) == m


def test_vtk_deep_copy_does_not_keep_the_ambient_colour():
    # A VTK quirk worth knowing (hand a property over with SetProperty, not DeepCopy):
    # vtkProperty.DeepCopy sets the colour from GetColor(), the coefficient-weighted mix of
    # the three colours, so with ambient and specular on, the ambient colour is that mix.
    m = sk.Material(color=(0.2, 0.4, 0.6), ambient=0.3, specular=0.4, specular_power=30)
    copy = vtk.vtkProperty()
    copy.DeepCopy(m.to_vtk())
    assert copy.GetDiffuseColor() == m.color
    assert copy.GetAmbientColor() != m.color
    np.testing.assert_allclose(copy.GetAmbientColor(), m.to_vtk().GetColor())


# -- per-point material as the reflection model reads it ---------------------------------------------
def test_point_material_expands_a_material_and_checks_a_point_material():
    from shadekit.material import point_material

    m = sk.Material(color=(1, 0.5, 0), ambient=0.2, diffuse=0.5, specular=0.3, specular_power=7)
    out = point_material(m, 10)
    for got, want in zip(out, m.per_point()):
        np.testing.assert_array_equal(got, want)
        assert got.flags.c_contiguous and got.dtype == np.float64
    fortran = np.asfortranarray(np.full((4, 3), 0.5))
    per_point = point_material(sk.PointMaterial(fortran, fortran, fortran, [1, 2, 3, 4]), 4)
    assert per_point.diffuse.flags.c_contiguous and per_point.specular_power.dtype == np.float64


@pytest.mark.parametrize(
    "material, message",
    [
        ("gold", "material must be a Material or a PointMaterial"),
        (
            sk.PointMaterial(np.zeros((2, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.ones(1)),
            r"material ambient must have 1 or 3 rows \(one per point\), got 2",
        ),
        (
            sk.PointMaterial(np.zeros((1, 3)), np.full((1, 3), -0.1), np.zeros((1, 3)), np.ones(1)),
            "material diffuse must be >= 0",
        ),
        (
            sk.PointMaterial(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1)),
            "material specular_power must be > 0",
        ),
        (
            sk.PointMaterial(np.zeros((1, 3)), np.zeros((1, 3)), np.full((1, 3), np.inf), np.ones(1)),
            "material specular must be finite",
        ),
    ],
)
def test_point_material_refusals(material, message):
    from shadekit.material import point_material

    with pytest.raises(sk.ValidationError, match=message):
        point_material(material, 3)


def test_point_material_without_value_checks_checks_shapes_only():
    from shadekit.material import point_material

    nan = sk.PointMaterial(np.full((1, 3), np.nan), np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1))
    assert np.isnan(point_material(nan, 3, check_values=False).ambient).all()
    with pytest.raises(sk.ValidationError, match="material specular_power"):
        point_material(
            sk.PointMaterial(np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 3)), np.ones((1, 2))),
            3,
            check_values=False,
        )
