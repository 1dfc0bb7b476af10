"""
Different coefficients for R, G and B
=====================================

Every coefficient of the model may be given per channel: "may use different
coefficients for RGB components". In shadekit ``ambient``, ``diffuse`` and ``specular``
each take a scalar or an RGB triple. A white sphere under a white light then takes its
colour from the coefficients alone: ``diffuse=(0.9, 0.5, 0.2)`` is orange, and a
``specular=(0.2, 0.5, 1.0)`` gives it a blue-white highlight. The second row shows the
three channels of the last image, each its own Phong model.
"""

import numpy as np

import shadekit as sk
from shadekit import gallery

# %%
materials = {
    "k_d = 0.6": sk.Material(diffuse=0.6),
    "k_d = (0.9, 0.5, 0.2)": sk.Material(diffuse=(0.9, 0.5, 0.2)),
    "+ k_s = (0.2, 0.5, 1.0)": sk.Material(diffuse=(0.9, 0.5, 0.2), specular=(0.2, 0.5, 1.0), specular_power=30),
}
fig = gallery.rgb_coefficients(materials, show=True)

# %%
# Diffuse only, the channels keep the ratio of the coefficients at every pixel.
orange = np.asarray(fig["k_d = (0.9, 0.5, 0.2)"].image)
lit = orange[..., 0] > 0.2
print("R : G : B =", (orange[lit] / orange[lit][:, [0]] * 0.9).mean(axis=0).round(6))

fig.show()  # run as a script, it also writes the figure next to the script
