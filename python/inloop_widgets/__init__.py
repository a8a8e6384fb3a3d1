"""The Chapter 25 widgets ("Learning in the Loop") as anywidgets for Jupyter and marimo.

``Clinic`` (the Calibration Clinic), ``TemperingLab`` and ``FilterTrainer`` render the
book's custom elements. Their front end is one self-contained ES module (``static/
widgets.mjs``, built from the repository's web/ sources by ``./build.sh build``): the
WebAssembly and the workers' code are inside it, so it needs no server path, no CORS and
no particular origin.

Traits: each widget's presets, typed as the widget sends them back. A preset left at
``None`` takes the widget's own default, which the widget then writes back. Setting a
trait from Python always applies, even to the value it held before; a value the reader
chose in the page stays until the reader or Python changes that same value. ``state`` is
the widget's whole settings as the page shows them (read it, do not set it).
"""

from pathlib import Path

import anywidget
import traitlets as t

__all__ = ["Clinic", "TemperingLab", "FilterTrainer", "BUNDLE"]
__version__ = "0.1.0"

#: The notebook bundle: the one front-end module of all three widgets.
BUNDLE = Path(__file__).parent / "static" / "widgets.mjs"

if not BUNDLE.is_file():
    raise ImportError(
        f"{BUNDLE} is missing: this copy of inloop_widgets was installed without its notebook "
        "bundle; run ./build.sh build in the repository, then pip install ./python again"
    )


class _Widget(anywidget.AnyWidget):
    """What the three widgets share: the bundle, the element's tag, panels and theme."""

    _esm = BUNDLE
    _element = t.Unicode("").tag(sync=True)

    panels = t.Unicode(
        "",
        help='The panels shown, comma-separated (e.g. "map,tiles"); "" shows them all. '
        "An unknown name is reported inside the widget.",
    ).tag(sync=True)
    theme = t.Enum(
        ["", "light", "dark"],
        default_value="",
        help='"light" or "dark"; "" follows the notebook (JupyterLab\'s or marimo\'s theme, '
        "switching with it), else the reader's colour scheme.",
    ).tag(sync=True)


class TemperingLab(_Widget):
    """The Tempering Lab: Monte Carlo localization with the likelihood raised to kappa.

    The robot is kidnapped at intervals; the tiles compare the observed effective sample
    size with the predicted exp(-kappa^2 s^2).

    Example::

        from inloop_widgets import TemperingLab
        lab = TemperingLab(kappa=0.5, particles=2000)
        lab            # displays it; lab.kappa follows the slider
        lab.kappa = 1.0
    """

    _element = t.Unicode("inloop-tempering").tag(sync=True)

    kappa = t.Float(
        None, allow_none=True, help="The tempering exponent kappa (the slider; None: the widget's default, 1)."
    ).tag(sync=True)
    seed = t.Int(None, allow_none=True, help="The run's seed (robot path, scans, kidnaps); None: the widget's default.").tag(
        sync=True
    )
    particles = t.Int(None, allow_none=True, help="How many particles; None: the widget's default. Not written back.").tag(
        sync=True
    )
    state = t.Dict(
        per_key_traits={"kappa": t.Float(), "seed": t.Int()},
        help="Written by the widget: {kappa: float (as shown, 2 decimals), seed: int}.",
    ).tag(sync=True)


class FilterTrainer(_Widget):
    """The Differentiable Filter Trainer: evidence descent on the noise parameters (r, q).

    The cheat box trains on the state NLL, which uses the truth.

    Example::

        from inloop_widgets import FilterTrainer
        trainer = FilterTrainer(lr=0.05)
        trainer        # displays it
        trainer.cheat = True
    """

    _element = t.Unicode("inloop-trainer").tag(sync=True)

    lr = t.Float(None, allow_none=True, help="The learning rate (the slider; None: the widget's default).").tag(sync=True)
    cheat = t.Bool(None, allow_none=True, help="Train on the state NLL (the cheat box); None: off.").tag(sync=True)
    seed = t.Int(None, allow_none=True, help="The simulated log's seed; None: the widget's default.").tag(sync=True)
    state = t.Dict(
        per_key_traits={"lr": t.Float(), "cheat": t.Bool(), "seed": t.Int()},
        help="Written by the widget: {lr: float (3 significant digits, as shown), cheat: bool, seed: int}.",
    ).tag(sync=True)


class Clinic(_Widget):
    """The Calibration Clinic: how well a beam model's claimed sigma_hit is calibrated.

    The slider sets the claimed width; the table's rows show the fitted models, the claims
    register the chapter's claims beside the numbers computed.

    Example::

        from inloop_widgets import Clinic
        clinic = Clinic(sigma_hit=0.05, panels="controls,tiles,reliability")
        clinic         # displays it; clinic.sigma_hit follows the slider
        clinic.row = "em"
    """

    _element = t.Unicode("inloop-clinic").tag(sync=True)

    sigma_hit = t.Float(
        None, allow_none=True, help="The claimed sigma_hit in metres (the slider; None: the widget's default)."
    ).tag(sync=True)
    seed = t.Int(None, allow_none=True, help="The scene's seed; None: the book's seed.").tag(sync=True)
    row = t.Unicode(
        None, allow_none=True, help='A table row to show (its id, e.g. "em"); None: the slider\'s model. Not written back.'
    ).tag(sync=True)
    state = t.Dict(
        per_key_traits={"sigma": t.Float(), "seed": t.Int(), "shown": t.Unicode()},
        help='Written by the widget: {sigma: float (m), seed: int, shown: "slider" or the row shown}.',
    ).tag(sync=True)
