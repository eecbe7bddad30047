from enum import StrEnum


class DashboardAssetName(StrEnum):
    APP_JS = "app.js"
    STYLE_CSS = "style.css"

    def __str__(self) -> str:
        return str(self.value)
