"""Build hook: a wheel without the notebook bundle would import but show nothing.

The bundle (inloop_widgets/static/widgets.mjs) is made from the repository's web/ sources
and wasm by ``./build.sh build``; this hook stops the build with that instruction when it
is missing, rather than let ``pip install ./python`` produce a package that cannot render.
"""

from pathlib import Path

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

BUNDLE = Path("inloop_widgets") / "static" / "widgets.mjs"


class CustomBuildHook(BuildHookInterface):
    """Refuses to build without the notebook bundle, naming the command that makes it."""

    def initialize(self, version, build_data):
        bundle = Path(self.root) / BUNDLE
        if not bundle.is_file() or bundle.stat().st_size == 0:
            raise RuntimeError(
                f"{bundle} is missing: the widgets' notebook bundle is a build output. "
                "Run ./build.sh build at the repository's root first (it builds the wasm and "
                "writes the bundle here), then pip install ./python again."
            )
