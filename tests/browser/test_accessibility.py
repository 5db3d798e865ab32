"""The book for every reader: accessibility (axe-core, WCAG 2.1 A and AA), dark mode, keyboard-only
use of a quiz and a simulation, and the built-in search, offline.

axe-core is the audit engine behind most accessibility checkers; ``axe-playwright-python``
injects the copy it ships with (no download) into each page. Every page of ``_toc.yml`` is
audited in the light and the dark theme with its collapsed parts (solutions, dropdowns)
opened, and a quiz again once answered, when its feedback and coloured choices show.
Screenshots of both themes land in ``_build/screenshots/light/`` and ``.../dark/``.
"""

from __future__ import annotations

import json
from urllib.parse import quote

import pytest

from .test_book import PAGES, ids_on, open_page

# The WCAG 2.0 and 2.1 success criteria of levels A and AA, by axe's tags. No rule is disabled.
WCAG_AA = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
MODES = ["light", "dark"]
# The chapters, and the pages Sphinx adds: the index, and the search page showing results.
AXE_PAGES = PAGES + ["genindex.html", "search.html?q=DAgger"]
QUIZ_PAGE = "chapters/01_behavioral_cloning.html"


def axe_violations(page, context: str | None = None) -> list[str]:
    """axe's WCAG 2.1 AA violations on ``page`` (or inside the element ``context``), one line
    each: rule, how many elements, the first element and axe's summary of what to fix."""
    from axe_playwright_python.sync_playwright import Axe

    options = {"runOnly": {"type": "tag", "values": WCAG_AA}, "resultTypes": ["violations"]}
    found = Axe().run(page, context=context, options=options).response["violations"]
    return [
        f"{v['id']} ({len(v['nodes'])}x, e.g. {v['nodes'][0]['target']}): "
        f"{' '.join(v['nodes'][0]['failureSummary'].split())[:300]}"
        for v in found
    ]


@pytest.fixture
def themed_page(offline_page, request):
    """An offline page whose reader chose the theme ``request.param`` (what the theme's switch
    stores in localStorage)."""
    offline_page.context.add_init_script(f"localStorage.setItem('mode', '{request.param}')")
    return offline_page


def open_themed(page, book_url: str, path: str, mode: str):
    open_page(page, book_url, path)
    assert page.evaluate("document.documentElement.dataset.theme") == mode
    return page


@pytest.mark.parametrize("themed_page", MODES, indirect=True, ids=MODES)
@pytest.mark.parametrize("path", AXE_PAGES)
def test_axe_finds_no_wcag_aa_violation(themed_page, book_url, path, screenshots, request):
    mode = request.node.callspec.params["themed_page"]
    page = open_themed(themed_page, book_url, path, mode)
    if path.startswith("search.html"):
        page.locator("#search-results ul.search li").first.wait_for(timeout=15_000)
    page.evaluate("document.querySelectorAll('details').forEach(d => { d.open = true; })")
    folder = screenshots / mode
    folder.mkdir(exist_ok=True)
    name = path.split("?")[0].replace("/", "-").removesuffix(".html")
    page.screenshot(path=str(folder / f"{name}.png"), full_page=True)
    assert axe_violations(page) == [], f"{path} ({mode} theme)"


def test_the_theme_switch_cycles_light_dark_and_auto(offline_page, book_url):
    page = open_page(offline_page, book_url, QUIZ_PAGE)
    seen = []
    for _ in range(3):
        page.locator(".theme-switch-button").first.click()
        seen.append(
            page.evaluate(
                "[document.documentElement.dataset.mode, document.documentElement.dataset.theme]"
            )
        )
    modes = [m for m, _ in seen]
    assert sorted(modes) == ["auto", "dark", "light"], seen
    for mode, theme in seen:
        if mode != "auto":
            assert theme == mode, seen
    page.emulate_media(color_scheme="dark")
    for _ in range(3):  # the switch cycles through three modes
        if page.evaluate("document.documentElement.dataset.mode") == "auto":
            break
        page.locator(".theme-switch-button").first.click()
    assert page.evaluate("document.documentElement.dataset.theme") == "dark"
    page.emulate_media(color_scheme="light")
    page.reload(wait_until="networkidle")  # "auto" follows the system's setting
    assert page.evaluate("document.documentElement.dataset.mode") == "auto"
    assert page.evaluate("document.documentElement.dataset.theme") == "light"


@pytest.mark.parametrize("themed_page", ["dark"], indirect=True)
def test_dark_mode_keeps_figures_on_a_white_card_with_their_own_colours(themed_page, book_url):
    page = open_themed(themed_page, book_url, QUIZ_PAGE, "dark")
    styles = page.eval_on_selector_all(
        "div.cell_output img",
        "els => els.map(e => [getComputedStyle(e).backgroundColor, getComputedStyle(e).filter])",
    )
    assert styles, "no figure on the page"
    assert {tuple(s) for s in styles} == {("rgb(255, 255, 255)", "none")}, styles
    body = page.evaluate("getComputedStyle(document.body).backgroundColor")
    assert body != "rgb(255, 255, 255)", "the page itself did not turn dark"


def _tab_until(page, predicate_js: str, limit: int = 60) -> None:
    """Press Tab until the focused element satisfies ``predicate_js`` (a JavaScript function of
    the element)."""
    for _ in range(limit):
        page.keyboard.press("Tab")
        if page.evaluate(f"({predicate_js})(document.activeElement)"):
            return
    raise AssertionError(f"{limit} presses of Tab never reached {predicate_js}")


def _outline_width(page) -> float:
    """The focus outline drawn around the focused element or the quiz choice holding it."""
    return page.evaluate(
        "(() => { const a = document.activeElement, e = a.closest('.MCButton') || a;"
        " return parseFloat(getComputedStyle(e).outlineWidth); })()"
    )


@pytest.mark.parametrize("themed_page", MODES, indirect=True, ids=MODES)
def test_a_quiz_is_answered_with_the_keyboard_alone(themed_page, book_url, screenshots, request):
    """From the quiz's heading (the page's contents link), Tab reaches each question; Space picks
    a choice, digits and Enter answer a numeric question; the feedback is right, focus is
    visible, and the answered quiz passes axe."""
    mode = request.node.callspec.params["themed_page"]
    page = open_themed(themed_page, book_url, QUIZ_PAGE + "#self-check-quiz", mode)
    (quiz_id,) = ids_on(page, "div[data-shufflequestions]")
    questions = page.evaluate(f"window['questions{quiz_id}']")
    wraps = page.locator(f"#{quiz_id} .Quiz")
    kinds = [q["type"] for q in questions]
    assert {"multiple_choice", "numeric", "many_choice"} <= set(kinds), kinds
    for i, q in enumerate(questions):
        # The answer's control (math in the question text takes the focus on the way).
        in_question = (
            f"e => e.tagName === 'INPUT' && e.closest('#{quiz_id} .Quiz')"
            f" === document.querySelectorAll('#{quiz_id} .Quiz')[{i}]"
        )
        _tab_until(page, in_question)
        assert _outline_width(page) >= 2, f"question {i}: the focused control is not outlined"
        if q["type"] == "numeric":
            lo, hi = q["answers"][0]["range"]
            page.keyboard.type(f"{(lo + hi) / 2:.6g}")
            page.keyboard.press("Enter")
            expected = "correct"
        else:
            # The first choice has the focus: Space picks it; its feedback says whether it is right.
            page.keyboard.press("Space")
            expected = "correct" if q["answers"][0]["correct"] else "incorrect"
        feedback = wraps.nth(i).locator(".Feedback")
        feedback.wait_for(state="visible", timeout=5_000)
        assert expected in feedback.get_attribute("class").split(), (i, q["question"][:50])
    page.locator(f"#{quiz_id}").screenshot(path=str(screenshots / mode / "quiz-by-keyboard.png"))
    assert page.errors == []
    # (after the page's own errors: axe's style-sheet preload asks for an @import'ed file
    # relative to the page instead of its style sheet, a 404 of axe's own)
    assert axe_violations(page, context=f"#{quiz_id}") == []


def test_a_simulation_is_moved_with_the_keyboard_alone(offline_page, book_url, screenshots):
    """Tab reaches the simulation's slider; arrow keys step it through its values, each showing
    its precomputed frame, the value read out as itself (not its index)."""
    page = open_page(offline_page, book_url, QUIZ_PAGE)
    (sim_id,) = ids_on(page, "div.ilsim")
    root = page.locator(f"#{sim_id}")
    data = json.loads(root.locator("script.ilsim-data").text_content())
    control = next(c for c in data["controls"] if _is_slider(root, c))
    page.evaluate(f"window.location.hash = '#{sim_id}'")  # the reader scrolled to it
    slider = f'#{sim_id} input[data-control="{control["name"]}"]'
    _tab_until(page, f"e => e.matches('{slider}')")
    index = {c["name"]: _control_index(root, c) for c in data["controls"]}
    for key, step in (("ArrowRight", 1), ("ArrowRight", 1), ("ArrowLeft", -1)):
        page.keyboard.press(key)
        index[control["name"]] += step
        assert int(page.locator(slider).input_value()) == index[control["name"]]
        frame = data["frames"]["|".join(str(index[c["name"]]) for c in data["controls"])]
        assert root.locator("img.ilsim-frame").get_attribute("src") == frame["src"]
        assert root.locator(".ilsim-summary").inner_text() == frame["summary"]
        shown = str(control["values"][index[control["name"]]])
        assert page.locator(slider).get_attribute("aria-valuetext") == shown
    root.screenshot(path=str(screenshots / "simulation-by-keyboard.png"))
    assert page.errors == []
    assert axe_violations(page, context=f"#{sim_id}") == []


def _is_slider(root, control: dict) -> bool:
    return root.locator(f'[data-control="{control["name"]}"]').get_attribute("type") == "range"


def _control_index(root, control: dict) -> int:
    el = root.locator(f'[data-control="{control["name"]}"]')
    if _is_slider(root, control):
        return int(el.input_value())
    return int(el.get_attribute("aria-pressed") == "true")


SEARCHES = {
    "DAgger": "chapters/02_dagger.html",
    "soft value iteration": "chapters/05_maxent_irl.html",
    "Bradley": "chapters/09_connections.html",
}


@pytest.mark.parametrize("query", list(SEARCHES))
def test_search_finds_the_page_offline(offline_page, book_url, query):
    page = offline_page
    page.goto(f"{book_url}search.html?q={quote(query)}", wait_until="networkidle")
    results = page.locator("#search-results ul.search li a")
    results.first.wait_for(timeout=15_000)
    hrefs = results.evaluate_all("els => els.map(e => e.getAttribute('href'))")
    assert any(h.split("#")[0].endswith(SEARCHES[query]) for h in hrefs), hrefs
    assert page.blocked == [], page.blocked
    assert page.errors == []
