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


# written into a YAML file (a warning in a report), a sentence is the English it reads
yaml.SafeDumper.add_representer(Text, lambda dumper, text: dumper.represent_str(str(text)))

