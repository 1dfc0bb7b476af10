"""
Total illumination and overflow
===============================

The total is :math:`I = I_a + \\sum_{\\text{lights}} (I_d + I_s)`, per RGB channel, and
nothing keeps it below 1: "beware of overflows". A framebuffer clamps each channel to
[0, 1], which also shifts the hue where one channel saturates before the others.
``sk.render`` clamps as the framebuffer does and counts the clipped values
(``image.overflow``); ``sk.illuminate(..., clamp=False)`` keeps the raw sum.

Here an orange sphere (``color=(1, 0.75, 0.3)``) is lit head-on by a light of intensity
1.6, in parallel projection, so that every number can be worked by hand: the red channel
is :math:`0.05 + 1.44\\cos\\theta` and exceeds 1 where :math:`\\cos\\theta > 0.66`.
"""

import shadekit as sk
from shadekit import gallery

# %%
# The scene, then the clamped image, the raw sum and the channels above 1.
scene = gallery.sphere_scene(
    sk.Material(color=(1.0, 0.75, 0.3), ambient=0.1, diffuse=0.9),
    [sk.AmbientLight(intensity=0.5), sk.Headlight(intensity=1.6)],
    parallel_projection=True,
)
fig = gallery.overflow(scene, show=True)

# %%
# On a sphere seen in parallel projection :math:`\cos\theta = \sqrt{1 - r^2}`, so a
# channel overflows on the fraction :math:`1 - t^2` of the disc, with
# :math:`t = (1 - k_a L_a C) / (k_d L C)`.
covered = fig["clamped to [0, 1]"].image.gbuffer.mask
above = fig["channels above 1"].image
for c, (name, color) in enumerate(zip("RGB", (1.0, 0.75, 0.3))):
    t = (1 - 0.05 * color) / (1.44 * color)
    print(f"{name}: {above[..., c][covered].mean():.3f} of the disc overflows; by hand {max(0.0, 1 - t * t):.3f}")
print("values clamped:", fig["clamped to [0, 1]"].image.overflow)

fig.show()  # run as a script, it also writes the figure next to the script
