//! Paper stocks: what each saliency cluster is cut from (paper section 7.1: "the more likely a
//! surface point of the mesh will be grasped or touched, the more sturdy or stronger the paper
//! material can be").
//!
//! A stock file (`profiles/paper/*.toml`) lists stocks from flimsiest to sturdiest:
//!
//! ```toml
//! name = "default"
//! [[stock]]
//! name = "80 gsm paper"
//! grammage_gsm = 80
//! thickness_mm = 0.10
//! color = "#d6e6ff"   # the swatch in the legend
//! ```
//!
//! Clusters (0 = least salient) are spread evenly over the stocks so that the most salient
//! cluster always gets the sturdiest stock and the least salient the flimsiest:
//! cluster `c` of `k` takes stock `round(c (s - 1) / (k - 1))`. A single cluster (no saliency)
//! takes the middle stock, `s / 2` rounded down, for s > 1 the sturdier of the two middle ones
//! when s is even.

use std::io::Read;

/// One paper stock.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Stock {
    pub name: String,
    pub grammage_gsm: f64,
    #[serde(default)]
    pub thickness_mm: Option<f64>,
    /// `#rrggbb`, the legend swatch and tab tint.
    #[serde(default = "default_color")]
    pub color: String,
    #[serde(default)]
    pub note: Option<String>,
}

fn default_color() -> String {
    "#e8e8e8".into()
}

/// A list of stocks, flimsiest first.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StockSet {
    pub name: String,
    #[serde(rename = "stock")]
    pub stocks: Vec<Stock>,
}

/// Why a stock file is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StockError {
    #[error("cannot read the stock file: {0}")]
    Io(String),
    #[error("not a valid stock file: {0}")]
    Toml(String),
    #[error("the stock file lists no stocks: add at least one [[stock]] table")]
    Empty,
    #[error(
        "stock `{later}` ({later_gsm} gsm) comes after `{earlier}` ({earlier_gsm} gsm): list stocks from flimsiest to sturdiest (increasing grammage)"
    )]
    Order {
        earlier: String,
        earlier_gsm: f64,
        later: String,
        later_gsm: f64,
    },
    #[error("stock `{0}` has a grammage that is not a positive number")]
    BadGrammage(String),
    #[error("stock `{name}` has colour `{color}`: write it as #rrggbb")]
    BadColor { name: String, color: String },
    #[error(
        "{clusters} clusters but only {stocks} stocks: use --clusters {stocks} or fewer, or a stock file with more stocks"
    )]
    TooManyClusters { clusters: usize, stocks: usize },
}

/// The default stock set (`profiles/paper/default.toml`, built in).
pub const DEFAULT_STOCKS: &str = include_str!("../../../profiles/paper/default.toml");

/// Parses and checks a stock file.
pub fn parse_stocks(text: &str) -> Result<StockSet, StockError> {
    let set: StockSet = toml::from_str(text).map_err(|e| StockError::Toml(e.to_string()))?;
    if set.stocks.is_empty() {
        return Err(StockError::Empty);
    }
    for s in &set.stocks {
        if !(s.grammage_gsm > 0.0 && s.grammage_gsm.is_finite()) {
            return Err(StockError::BadGrammage(s.name.clone()));
        }
        let c = s.color.as_bytes();
        if c.len() != 7 || c[0] != b'#' || !c[1..].iter().all(u8::is_ascii_hexdigit) {
            return Err(StockError::BadColor {
                name: s.name.clone(),
                color: s.color.clone(),
            });
        }
    }
    for w in set.stocks.windows(2) {
        if w[1].grammage_gsm < w[0].grammage_gsm {
            return Err(StockError::Order {
                earlier: w[0].name.clone(),
                earlier_gsm: w[0].grammage_gsm,
                later: w[1].name.clone(),
                later_gsm: w[1].grammage_gsm,
            });
        }
    }
    Ok(set)
}

/// Reads a stock file.
pub fn read_stocks(mut r: impl Read) -> Result<StockSet, StockError> {
    let mut s = String::new();
    r.read_to_string(&mut s)
        .map_err(|e| StockError::Io(e.to_string()))?;
    parse_stocks(&s)
}

/// The default stocks.
pub fn default_stocks() -> StockSet {
    parse_stocks(DEFAULT_STOCKS).expect("the built-in stock file is valid")
}

/// The stock of each of `clusters` clusters (see the module docs).
pub fn assign_stocks(clusters: usize, stocks: usize) -> Result<Vec<usize>, StockError> {
    if clusters > stocks {
        return Err(StockError::TooManyClusters { clusters, stocks });
    }
    Ok((0..clusters)
        .map(|c| cluster::assign::sturdiest_to_most_salient(c, clusters, stocks))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_stocks_parse_in_order() {
        let s = default_stocks();
        assert_eq!(s.stocks.len(), 4);
        assert!(
            s.stocks
                .windows(2)
                .all(|w| w[0].grammage_gsm < w[1].grammage_gsm)
        );
    }

    #[test]
    fn the_most_salient_cluster_gets_the_sturdiest_stock() {
        assert_eq!(assign_stocks(4, 4).unwrap(), vec![0, 1, 2, 3]);
        assert_eq!(assign_stocks(3, 4).unwrap(), vec![0, 2, 3]);
        assert_eq!(assign_stocks(2, 4).unwrap(), vec![0, 3]);
        assert_eq!(assign_stocks(1, 4).unwrap(), vec![2]);
        assert!(assign_stocks(5, 4).is_err());
    }

    #[test]
    fn misordered_stocks_are_refused() {
        let t = "name = \"x\"\n[[stock]]\nname = \"card\"\ngrammage_gsm = 300\n[[stock]]\nname = \"paper\"\ngrammage_gsm = 80\n";
        assert!(matches!(parse_stocks(t), Err(StockError::Order { .. })));
        assert!(matches!(
            parse_stocks("name = \"x\"\nstock = []\n"),
            Err(StockError::Empty)
        ));
    }
}
