"""The application's languages: English (the source text) and Simplified Chinese.

At start-up, after the QApplication exists and before any window is built:

    install_translators(choose_language(settings))

A settings dialog offers `LANGUAGES`, stores the choice with `save_language` (None:
follow the system) and calls `install_translators` again; windows and wizards opened
after that speak the new language (those already open keep their text).

The translations are `resources/translations/rotvis_<code>.qm` (`make translations`
builds them from the sources), plus Qt's own `qtbase_<code>.qm` for the standard
buttons (a wizard's Next, Back, Cancel; a dialog's Save, Close).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

from app.gui.qt import QtCore

LOG = logging.getLogger("rotvis")

# code -> the language's name in itself (a language list shows each in its own words)
LANGUAGES = {"en": "English", "zh_CN": "简体中文"}
SOURCE_LANGUAGE = "en"  # the text in the code: needs no translator
SETTING_KEY = "language"
_TRANSLATOR_NAME = "rotvis-translator"  # marks the translators installed here


def resources_dir() -> Path:
    """The application's resources folder: at the bundle's root in a PyInstaller bundle
    (sys._MEIPASS), else beside the `app` package (a checkout or an editable install)."""
    bundle = getattr(sys, "_MEIPASS", None)
    if bundle:
        return Path(bundle) / "resources"
    return Path(__file__).resolve().parents[2] / "resources"


def translations_dir() -> Path:
    """Where rotvis_<code>.ts and rotvis_<code>.qm are."""
    return resources_dir() / "translations"


def system_language(locale: QtCore.QLocale | None = None) -> str:
    """The language for a locale (default: the system's): zh_CN for any Chinese, else en."""
    locale = QtCore.QLocale.system() if locale is None else locale
    return "zh_CN" if locale.language() == QtCore.QLocale.Chinese else "en"


def choose_language(settings: QtCore.QSettings,
                    locale: QtCore.QLocale | None = None) -> str:
    """The saved `language` setting when it names one of LANGUAGES, else the system's."""
    saved = settings.value(SETTING_KEY)
    if isinstance(saved, str) and saved in LANGUAGES:
        return saved
    return system_language(locale)


def save_language(settings: QtCore.QSettings, language: str | None) -> None:
    """Keep the choice for the next start; None forgets it (the system's language)."""
    if language is None:
        settings.remove(SETTING_KEY)
        return
    if language not in LANGUAGES:
        raise ValueError(f"unknown language {language!r}; one of {', '.join(LANGUAGES)}")
    settings.setValue(SETTING_KEY, language)


def install_translators(language: str,
                        app: QtCore.QCoreApplication | None = None) -> list[QtCore.QTranslator]:
    """Put `language` in place on `app` (default: the running application), in place of
    whatever an earlier call installed; return the translators installed (none for
    English). A translation file that is missing or unreadable is a warning in the log,
    and its strings stay in English.

    The translators are children of the application, which keeps them alive.
    """
    if language not in LANGUAGES:
        raise ValueError(f"unknown language {language!r}; one of {', '.join(LANGUAGES)}")
    app = app or QtCore.QCoreApplication.instance()
    if app is None:
        raise RuntimeError("install_translators needs a QApplication first")
    remove_translators(app)
    if language == SOURCE_LANGUAGE:
        return []
    installed = []
    for name, folder in ((f"rotvis_{language}", translations_dir()),
                         (f"qtbase_{language}",
                          Path(QtCore.QLibraryInfo.path(QtCore.QLibraryInfo.TranslationsPath)))):
        translator = QtCore.QTranslator(app)
        translator.setObjectName(_TRANSLATOR_NAME)
        if translator.load(name, str(folder)) and app.installTranslator(translator):
            installed.append(translator)
        else:
            LOG.warning("no translation %s.qm in %s: those texts stay in English", name, folder)
            translator.setParent(None)
    return installed


def remove_translators(app: QtCore.QCoreApplication | None = None) -> None:
    """Back to English: take out the translators `install_translators` put in."""
    app = app or QtCore.QCoreApplication.instance()
    if app is None:
        return
    for translator in app.findChildren(QtCore.QTranslator, _TRANSLATOR_NAME):
        app.removeTranslator(translator)
        translator.setParent(None)  # back to Python, which drops it


def translated(text: str) -> str:
    """A sentence of core's (`core.messages.say`) in the installed language: its template
    translated (in the application's words where core's name the command line:
    `app.gui.application_words`), its parameters put back (each translated in turn); any
    other text, and a translation that lost a placeholder, as it is in English."""
    from app.gui.application_words import APPLICATION_WORDS
    from core.messages import Text

    if not isinstance(text, Text):
        return text
    params = {k: translated(v) if isinstance(v, Text) else v for k, v in text.params.items()}
    if text.template in APPLICATION_WORDS:  # the command line's words: the window's own
        template = QtCore.QCoreApplication.translate("Application",
                                                     APPLICATION_WORDS[text.template])
    else:
        template = QtCore.QCoreApplication.translate("core", text.template)
    try:
        return template.format(**params)
    except (KeyError, IndexError, ValueError):
        return str(text)


def error_sentence(error: Exception) -> str:
    """An error of rotvis's as one sentence in the installed language: where it happened
    (the place, or the device) and what, the what translated where core or devices said
    it with `say`."""
    from core.errors import DeviceError, InputError

    if isinstance(error, InputError):
        what = translated(error.message)
        return f"{error.where}: {what}" if error.where else what
    if isinstance(error, DeviceError):
        return f"{error.device}: {translated(error.sentence)}"
    sentence = error.args[0] if len(error.args) == 1 else None  # another error's one sentence
    return translated(sentence) if isinstance(sentence, str) else str(error)

