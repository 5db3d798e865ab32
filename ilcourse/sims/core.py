"""How every simulation of the course is built: declared once, shown live and in the static book.

A :class:`Simulation` is a pure function from control values to a result (``compute``),
a way to draw a result (``draw``) and a one-line summary of it (``summary``). From that
one declaration come

* :meth:`Simulation.live_app`, an ipywidgets app for a running kernel: sliders and
  toggles that recompute and redraw on every change;
* :meth:`Simulation.static_html`, a kernel-free version for the rendered book: every
  combination of control values is computed and drawn in advance, and a few lines of
  plain JavaScript swap the pictures (no network, no kernel);
* :meth:`Simulation.show`, a single notebook output carrying both. JupyterLab renders
  the widget; the book, whose ``_config.yml`` prefers ``text/html``, renders the static
  version. Both show pictures made by the same ``render`` call.

Controls take a finite list of values, so that the static version can hold all of them.
Matplotlib and ipywidgets are imported when a simulation is rendered.
"""

from __future__ import annotations

import base64
import html
import io
import itertools
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

PLAY_INTERVAL_MS = 700  # one frame per step of a playing control


@dataclass(frozen=True)
class Control:
    """A control of a simulation: a slider over ``values``, or a toggle when the values are
    (False, True).

    With ``play=True`` the slider gets a Run button that steps through the values in order,
    one frame every :data:`PLAY_INTERVAL_MS` (an iteration counter, as in Simulation 4).
    """

    name: str
    label: str
    values: tuple
    default: Any = None
    play: bool = False

    def __post_init__(self) -> None:
        if not self.values:
            raise ValueError(f"control {self.name!r} needs at least one value")
        if any(v in self.values[:i] for i, v in enumerate(self.values)):
            raise ValueError(f"control {self.name!r}: values must be distinct, got {self.values}")
        default = self.values[0] if self.default is None else self.default
        if default not in self.values:
            raise ValueError(
                f"control {self.name!r}: default {default!r} is not among its values {self.values}"
            )
        object.__setattr__(self, "default", default)
        if self.play and self.is_toggle:
            raise ValueError(f"control {self.name!r}: only a slider can play, not a toggle")

    @property
    def is_toggle(self) -> bool:
        return tuple(self.values) == (False, True)


@dataclass(frozen=True)
class Simulation:
    """A simulation declared once.

    Parameters
    ----------
    name : str
        Identifier (letters, digits, dashes); used for element ids in the page.
    title : str
        Shown above the controls.
    controls : tuple of Control
    compute : callable
        ``compute(**params) -> dict``, pure and deterministic (seeded inside).
    draw : callable
        ``draw(fig, result, params)`` draws ``result`` into a matplotlib Figure.
    summary : callable
        ``summary(result) -> str``, the values shown under the picture.
    alt : str
        Alternative text of the picture.
    figsize : tuple of float
    dpi : int
        Resolution of the pictures (frames of the static version are embedded in the page).
    """

    name: str
    title: str
    controls: tuple[Control, ...]
    compute: Callable[..., dict]
    draw: Callable[..., None]
    summary: Callable[[dict], str]
    alt: str = ""
    figsize: tuple[float, float] = (7.0, 3.4)
    dpi: int = 80
    _cache: dict = field(default_factory=dict, repr=False, compare=False)
    _frames: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.name.replace("-", "").isalnum():
            raise ValueError(
                f"simulation name must be letters, digits and dashes, got {self.name!r}"
            )
        names = [c.name for c in self.controls]
        if len(set(names)) < len(names):
            raise ValueError(f"{self.name}: controls must have distinct names, got {names}")

    # -- the pure part ----------------------------------------------------------
    def defaults(self) -> dict[str, Any]:
        return {c.name: c.default for c in self.controls}

    def params(self, **changes) -> dict[str, Any]:
        """Control values with ``changes`` applied; unknown names or values raise."""
        params = self.defaults()
        for name, value in changes.items():
            control = next((c for c in self.controls if c.name == name), None)
            if control is None:
                raise ValueError(
                    f"{self.name} has no control {name!r}; "
                    f"controls: {[c.name for c in self.controls]}"
                )
            if value not in control.values:
                raise ValueError(f"{self.name}: {name}={value!r} is not one of {control.values}")
            params[name] = value
        return params

    def result(self, **changes) -> dict:
        """``compute`` at the given control values (memoised: simulations are pure)."""
        params = self.params(**changes)
        key = tuple(params[c.name] for c in self.controls)
        if key not in self._cache:
            self._cache[key] = self.compute(**params)
        return self._cache[key]

    def render(self, **changes) -> tuple[bytes, str]:
        """PNG of the drawn result and its summary line, at the given control values (memoised).

        The live app and the static version share these frames, so after :meth:`show`
        (which renders every frame for the book) moving a control only looks a frame up.
        """
        params = self.params(**changes)
        key = _key(self.controls, params)
        if key not in self._frames:
            self._frames[key] = self._draw_png(params)
        return self._frames[key]

    def _draw_png(self, params: dict) -> tuple[bytes, str]:
        from matplotlib.figure import Figure

        result = self.result(**params)
        fig = Figure(figsize=self.figsize, dpi=self.dpi)
        self.draw(fig, result, params)
        return _png(fig), self.summary(result)

    def clear_cache(self) -> None:
        """Forget computed results and drawn frames (after editing the simulation's code, or for
        timing)."""
        self._cache.clear()
        self._frames.clear()

    def combinations(self) -> list[dict[str, Any]]:
        """Every combination of control values, in a fixed order."""
        names = [c.name for c in self.controls]
        return [
            dict(zip(names, values, strict=True))
            for values in itertools.product(*(c.values for c in self.controls))
        ]

    # -- the kernel-free version ---------------------------------------------------
    def static_html(self) -> str:
        """Self-contained HTML: every frame precomputed, plain JavaScript to switch between them."""
        frames = {}
        for params in self.combinations():
            png, text = self.render(**params)
            frames[_key(self.controls, params)] = {
                "src": "data:image/png;base64," + base64.b64encode(png).decode(),
                "summary": text,
            }
        first = frames[_key(self.controls, self.defaults())]
        root = f"ilsim-{self.name}"
        controls_html = "\n".join(_control_html(c) for c in self.controls)
        data = json.dumps(
            {
                "controls": [{"name": c.name, "values": list(c.values)} for c in self.controls],
                "frames": frames,
            }
        )
        play = (
            _PLAY_SCRIPT.replace("PLAY_MS", str(PLAY_INTERVAL_MS))
            if any(c.play for c in self.controls)
            else ""
        )
        script = _STATIC_SCRIPT.replace("ROOT_ID", root).replace("PLAY_SCRIPT", play)
        return _STATIC_TEMPLATE.format(
            root=root,
            title=html.escape(self.title),
            controls=controls_html,
            src=first["src"],
            alt=html.escape(self.alt or self.title),
            summary=html.escape(first["summary"]),
            data=data.replace("</", "<\\/"),
            script=script,
        )

    # -- the live version -------------------------------------------------------
    def live_app(self) -> LiveApp:
        """An ipywidgets app that recomputes and redraws on every change of a control."""
        return LiveApp(self)

    def show(self):
        """Display one output holding the live widget and, as ``text/html``, the static version."""
        from IPython.display import display

        app = self.live_app()
        bundle = dict(app.widget._repr_mimebundle_())
        bundle["text/html"] = self.static_html()
        bundle["text/plain"] = (
            f"<simulation {self.name}: run the notebook in JupyterLab for the live version>"
        )
        display(bundle, raw=True)
        return None


class LiveApp:
    """The live side of a :class:`Simulation`: one widget per control, the picture and its
    summary."""

    def __init__(self, sim: Simulation) -> None:
        import ipywidgets as w

        self.sim = sim
        self.inputs = {c.name: _widget(w, c) for c in sim.controls}
        players = [_player(w, c, self.inputs[c.name]) for c in sim.controls if c.play]
        png, text = sim.render()
        self.image = w.Image(value=png, format="png", layout=w.Layout(max_width="100%"))
        self.label = w.HTML(value=html.escape(text, quote=False))
        for widget in self.inputs.values():
            widget.observe(self._on_change, names="value")
        header = w.HTML(value=f"<b>{html.escape(sim.title)}</b>")
        self.widget = w.VBox(
            [header, w.HBox(players + list(self.inputs.values())), self.image, self.label]
        )

    def params(self) -> dict[str, Any]:
        return {name: widget.value for name, widget in self.inputs.items()}

    def _on_change(self, _change=None) -> None:
        png, text = self.sim.render(**self.params())
        self.image.value = png
        self.label.value = html.escape(text, quote=False)

    def set(self, **values) -> None:
        """Move controls programmatically (as a learner would), triggering the redraw."""
        self.sim.params(**values)  # validate first
        for name, value in values.items():
            self.inputs[name].value = value


def _png(fig) -> bytes:
    """The figure as a palette PNG (a few times smaller than RGBA: the static version embeds
    every frame)."""
    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    image = Image.open(io.BytesIO(buf.getvalue())).convert("RGB").quantize(colors=128)
    out = io.BytesIO()
    image.save(out, format="PNG", optimize=True)
    return out.getvalue()


def _widget(w, c: Control):
    style = {"description_width": "initial"}
    if c.is_toggle:
        return w.ToggleButton(value=c.default, description=c.label)
    if all(isinstance(v, int) and not isinstance(v, bool) for v in c.values) and list(
        c.values
    ) == list(range(c.values[0], c.values[-1] + 1)):
        return w.IntSlider(
            value=c.default,
            min=c.values[0],
            max=c.values[-1],
            description=c.label,
            continuous_update=False,
            style=style,
        )
    return w.SelectionSlider(
        options=list(c.values),
        value=c.default,
        description=c.label,
        continuous_update=False,
        style=style,
    )


def _player(w, c: Control, slider):
    """A Run button for ``slider``, linked in the browser (its steps reach the kernel as slider
    changes)."""
    if isinstance(slider, w.IntSlider):
        play = w.Play(
            value=slider.value,
            min=slider.min,
            max=slider.max,
            interval=PLAY_INTERVAL_MS,
            description="Run",
        )
        w.jslink((play, "value"), (slider, "value"))
    else:
        play = w.Play(
            value=slider.index,
            min=0,
            max=len(c.values) - 1,
            interval=PLAY_INTERVAL_MS,
            description="Run",
        )
        w.jslink((play, "value"), (slider, "index"))
    return play


def _key(controls: tuple[Control, ...], params: dict) -> str:
    """Frame key: the index of each control's value, joined by '|' (the JavaScript builds the
    same)."""
    return "|".join(str(list(c.values).index(params[c.name])) for c in controls)


def _control_html(c: Control) -> str:
    if c.is_toggle:
        pressed = "true" if c.default else "false"
        return (
            f'<button type="button" class="ilsim-toggle" data-control="{c.name}" '
            f'aria-pressed="{pressed}">{html.escape(c.label)}</button>'
        )
    index = list(c.values).index(c.default)
    play = (
        f'<button type="button" class="ilsim-play" data-play="{c.name}">▶ Run</button> '
        if c.play
        else ""
    )
    return (
        play + f'<label class="ilsim-slider">{html.escape(c.label)} '
        f'<input type="range" data-control="{c.name}" min="0" max="{len(c.values) - 1}" '
        f'step="1" value="{index}" aria-label="{html.escape(c.label)}" '
        f'aria-valuetext="{html.escape(str(c.default))}"> '
        f'<output class="ilsim-value">{html.escape(str(c.default))}</output></label>'
    )


_STATIC_TEMPLATE = """<div class="ilsim" id="{root}">
<style>
#{root} {{ border: 1px solid #ccc; border-radius: 6px; padding: 0.6em; margin: 0.5em 0; }}
#{root} .ilsim-controls {{ display: flex; flex-wrap: wrap; gap: 1em; align-items: center; \
margin-bottom: 0.4em; }}
#{root} .ilsim-toggle[aria-pressed="true"] {{ background: #0072B2; color: white; }}
#{root} img {{ max-width: 100%; height: auto; }}
</style>
<div class="ilsim-title"><b>{title}</b></div>
<div class="ilsim-controls">
{controls}
</div>
<img class="ilsim-frame" src="{src}" alt="{alt}">
<div class="ilsim-summary" aria-live="polite">{summary}</div>
<script type="application/json" class="ilsim-data">{data}</script>
<script>{script}</script>
</div>"""

_PLAY_SCRIPT = """  root.querySelectorAll(".ilsim-play").forEach(function (button) {
    var el = root.querySelector('[data-control="' + button.getAttribute("data-play") + '"]');
    var timer = null;
    function step(value) { el.value = String(value); el.dispatchEvent(new Event("input")); }
    function stop() { clearInterval(timer); timer = null; button.textContent = "\\u25B6 Run"; }
    button.addEventListener("click", function () {
      if (timer) { stop(); return; }
      step(0);
      button.textContent = "\\u25A0 Stop";
      timer = setInterval(function () {
        var next = Number(el.value) + 1;
        if (next <= Number(el.max)) { step(next); }
        if (next >= Number(el.max)) { stop(); }
      }, PLAY_MS);
    });
  });
"""

_STATIC_SCRIPT = """(function () {
  var root = document.getElementById("ROOT_ID");
  if (!root) { return; }
  var data = JSON.parse(root.querySelector(".ilsim-data").textContent);
  var index = {};
  data.controls.forEach(function (c) {
    var el = root.querySelector('[data-control="' + c.name + '"]');
    index[c.name] = el.tagName === "BUTTON" ? (el.getAttribute("aria-pressed") === "true" ? 1 : 0) \
: Number(el.value);
  });
  function redraw() {
    var frame = data.frames[data.controls.map(function (c) { return index[c.name]; }).join("|")];
    root.querySelector(".ilsim-frame").src = frame.src;
    root.querySelector(".ilsim-summary").textContent = frame.summary;
  }
PLAY_SCRIPT  data.controls.forEach(function (c) {
    var el = root.querySelector('[data-control="' + c.name + '"]');
    if (el.tagName === "BUTTON") {
      el.addEventListener("click", function () {
        index[c.name] = 1 - index[c.name];
        el.setAttribute("aria-pressed", index[c.name] ? "true" : "false");
        redraw();
      });
    } else {
      el.addEventListener("input", function () {
        index[c.name] = Number(el.value);
        var shown = String(c.values[index[c.name]]);
        el.parentNode.querySelector(".ilsim-value").textContent = shown;
        el.setAttribute("aria-valuetext", shown);  // read out the value, not its index
        redraw();
      });
    }
  });
})();"""
