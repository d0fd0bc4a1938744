"""A test campaign: many recordings, their squeal events, each matched to the predicted modes.

- :mod:`~squeal_delay.campaign.recordings`: the recording sheet, the events per recording, the match with the mode
  sheet, the bundled stand-in campaign.

May import: :mod:`squeal_delay.signals`, :mod:`squeal_delay.stability` and the base modules.
"""
