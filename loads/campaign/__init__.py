"""Load-case campaigns: a matrix of cases on one vehicle, run serially, in local
processes or on a Dask cluster, stored case by case on disk, and enveloped.

* :mod:`loads.campaign.spec` - cases, grids, campaign files;
* :mod:`loads.campaign.cases` - the analyses a case can name and their typed outputs;
* :mod:`loads.campaign.store` - the resumable, checksummed record store;
* :mod:`loads.campaign.runner` - execution back-ends;
* :mod:`loads.campaign.envelopes` - envelopes with the governing cases.
"""

from loads.campaign.cases import ANALYSES, CaseOutput, Scalar, StationOutput
from loads.campaign.envelopes import Envelope, EnvelopeRow, envelopes
from loads.campaign.runner import CampaignResult, execute, run_campaign
from loads.campaign.spec import (
    Campaign,
    Case,
    default_campaign_path,
    grid,
    load_campaign,
    make_case,
)
from loads.campaign.store import Record, case_key, read_record, write_record

__all__ = [
    "ANALYSES",
    "Campaign",
    "CampaignResult",
    "Case",
    "CaseOutput",
    "Envelope",
    "EnvelopeRow",
    "Record",
    "Scalar",
    "StationOutput",
    "case_key",
    "default_campaign_path",
    "envelopes",
    "execute",
    "grid",
    "load_campaign",
    "make_case",
    "read_record",
    "run_campaign",
    "write_record",
]
