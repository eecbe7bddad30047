from enum import StrEnum


class EpisodeStatus(StrEnum):
    AWAITING_REWARD = "awaiting_reward"
    REWARDED = "rewarded"

    def __str__(self) -> str:
        return str(self.value)
