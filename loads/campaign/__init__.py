"""Load-case campaigns: a matrix of cases on one vehicle, run serially, in local
processes or on a Dask cluster, stored case by case on disk, and enveloped.

* :mod:`loads.campaign.spec` - cases, grids, campaign files;
* :mod:`loads.campaign.cases` - the analyses a case can name and their typed outputs;
* :mod:`loads.campaign.store` - the resumable, checksummed record store;
* :mod:`loads.campaign.runner` - execution back-ends;
* :mod:`loads.campaign.envelopes` - envelopes with the governing cases, and the
  statistics of each Monte-Carlo set;
* :mod:`loads.campaign.dispersions` - Monte-Carlo sets: distributions, correlations;
* :mod:`loads.campaign.variants` - vehicle parameters of a case (regional scale factors);
* :mod:`loads.campaign.statistics` - tolerance limits and order-statistic bounds;
* :mod:`loads.campaign.dask_backend` - the Dask back-end and its failures.
"""

from loads.campaign.cases import ANALYSES, CaseOutput, Scalar, StationOutput
from loads.campaign.dask_backend import ClusterLost
from loads.campaign.dispersions import Correlation, Dispersion, MonteCarlo
from loads.campaign.envelopes import Envelope, EnvelopeRow, envelopes, monte_carlo_statistics
from loads.campaign.runner import CampaignResult, execute, run_campaign
from loads.campaign.spec import (
    Campaign,
    Case,
    default_campaign_path,
    grid,
    load_campaign,
    make_case,
)
from loads.campaign.statistics import Level, OutputStatistics, tolerance_limit
from loads.campaign.store import Record, case_key, read_record, write_record
from loads.campaign.variants import Region

__all__ = [
    "ANALYSES",
    "Campaign",
    "CampaignResult",
    "Case",
    "CaseOutput",
    "ClusterLost",
    "Correlation",
    "Dispersion",
    "Envelope",
    "EnvelopeRow",
    "Level",
    "MonteCarlo",
    "OutputStatistics",
    "Record",
    "Region",
    "Scalar",
    "StationOutput",
    "case_key",
    "default_campaign_path",
    "envelopes",
    "execute",
    "grid",
    "load_campaign",
    "make_case",
    "monte_carlo_statistics",
    "read_record",
    "run_campaign",
    "tolerance_limit",
    "write_record",
]
