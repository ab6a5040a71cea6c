"""Core's sentences that a front end may show in another language: a warning, a figure's
label, a section's title, an error's message.

`say(template, **params)` is the English sentence (a `str`, so that every front end and
every test that reads English keeps working) that also carries its identity: the
template before its parameters went in, and the parameters. The desktop application
translates the template and puts the parameters back (`app.gui.i18n.translated`); the
command line prints the English. A parameter may itself be a sentence of `say`'s.

Templates are literal strings in the call, so that `make translations` finds them all
(`app/gui/core_texts.py` lists them for Qt's lupdate); a placeholder names what goes in
(`{image}`, `{rms_px:.3f}`), and a translation keeps every placeholder as it is.
"""

from __future__ import annotations

import yaml


class Text(str):
    """An English sentence with its `template` and `params` (see `say`)."""

    template: str
    params: dict

    def __new__(cls, template: str, params: dict):
        sentence = super().__new__(cls, template.format(**params))
        sentence.template, sentence.params = template, params
        return sentence

    def __reduce__(self):  # crosses process pools as itself
        return Text, (self.template, self.params)


def say(template: str, /, **params) -> Text:
    """The sentence `template.format(**params)`, keeping both for a translation."""
    return Text(template, params)


ALIKE_SHOWN = 3  # warnings of one kind said in full before the rest are summed up
NAMES_SHOWN = 3  # names a summary gives of the warnings it sums up


def summarised(warnings: list[str], shown: int = ALIKE_SHOWN) -> list[str]:
    """`warnings` with those of one kind past the first `shown` summed up in one sentence
    after the last of them: how many more, and the first names they were about. So that
    100,000 missing images are a few lines, not 100,000 (every front end prints them so;
    a `--json` result keeps them all). The order is kept.

    A warning is "NAME: what" as a rule: of one kind are those that say the same of
    different names (a sentence of `say`'s: one template, the same parameters but the
    name, its `image` or else its first; another text: the same after its first ": ")."""
    parts = [_name_and_kind(w) for w in warnings]
    total: dict[object, int] = {}
    for _, kind in parts:
        total[kind] = total.get(kind, 0) + 1
    seen: dict[object, list[str]] = {}
    out = []
    for warning, (name, kind) in zip(warnings, parts, strict=True):
        names = seen.setdefault(kind, [])
        names.append(name)
        if len(names) <= shown:
            out.append(warning)
        if len(names) == total[kind] > shown:
            rest = names[shown:]
            out.append(say("{count} more like these ({what}): {names}{more}",
                           count=len(rest), what=_said_of(warning, name),
                           names=", ".join(rest[:NAMES_SHOWN]),
                           more=", ..." if len(rest) > NAMES_SHOWN else ""))
    return out


def _name_and_kind(warning: str) -> tuple[str, object]:
    """(what `warning` is about, a key equal for the warnings of its kind)."""
    if isinstance(warning, Text) and warning.params:
        key = "image" if "image" in warning.params else next(iter(warning.params))
        others = tuple((k, str(v)) for k, v in warning.params.items() if k != key)
        return str(warning.params[key]), (warning.template, key, others)
    name, colon, rest = str(warning).partition(": ")
    return (name, rest) if colon else ("", str(warning))


def _said_of(warning: str, name: str) -> str:
    """What `warning` says of `name`: its text without "NAME: " before it."""
    text = str(warning)
    return text[len(name) + 2:] if name and text.startswith(f"{name}: ") else text


def sentence_document(text: str) -> dict | None:
    """A sentence of `say`'s as a file keeps it beside its English, to be translated when
    read again: {"template": ..., "params": {...}}, a parameter that is itself such a
    sentence written the same way; None for any other text."""
    if not isinstance(text, Text):
        return None
    return {"template": text.template,
            "params": {k: sentence_document(v) if isinstance(v, Text) else v
                       for k, v in text.params.items()}}


def sentence_from_document(document: object, english: str) -> str:
    """The sentence `sentence_document` wrote, or `english` as it is when the document is
    missing or does not give it back (another writer's, or a template that no longer
    formats)."""
    if not isinstance(document, dict) or not isinstance(document.get("template"), str) or \
            not isinstance(document.get("params"), dict):
        return english
    params = {k: sentence_from_document(v, "") if isinstance(v, dict) else v
              for k, v in document["params"].items()}
    try:
        return Text(document["template"], params)
    except (KeyError, IndexError, TypeError, ValueError):
        return english


# written into a YAML file (a warning in a report), a sentence is the English it reads,
# with PyYAML's emitter and with libyaml's (`core.files.SAFE_DUMPER`)
for _dumper in {yaml.SafeDumper, getattr(yaml, "CSafeDumper", yaml.SafeDumper)}:
    _dumper.add_representer(Text, lambda dumper, text: dumper.represent_str(str(text)))

