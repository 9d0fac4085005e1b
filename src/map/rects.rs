//! The blocked cells of a map as a few disjoint rectangles: the boxes of the physics world,
//! of the 3D view and of the Robot tab's top-down plot.

use super::{Cell, GridMap};

/// A rectangle of obstacle cells: `cols` × `rows` cells with `top_left` as its first cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellRect {
    /// The rectangle's top-left cell.
    pub top_left: Cell,
    /// Width in cells.
    pub cols: usize,
    /// Height in cells.
    pub rows: usize,
}

/// Covers the blocked cells of `map` with disjoint rectangles, greedily: the longest run along
/// a row, then as many rows below as repeat that run exactly.
pub fn merge_obstacles(map: &GridMap) -> Vec<CellRect> {
    let (width, height) = (map.width(), map.height());
    let mut covered = vec![false; width * height];
    let free = |covered: &[bool], col: usize, row: usize| {
        !map.is_blocked(Cell { col, row }) || covered[row * width + col]
    };
    let mut rects = Vec::new();
    for row in 0..height {
        for col in 0..width {
            if free(&covered, col, row) {
                continue;
            }
            let cols = (col..width)
                .take_while(|&c| !free(&covered, c, row))
                .count();
            let rows = (row..height)
                .take_while(|&r| (col..col + cols).all(|c| !free(&covered, c, r)))
                .count();
            for r in row..row + rows {
                for c in col..col + cols {
                    covered[r * width + c] = true;
                }
            }
            rects.push(CellRect {
                top_left: Cell { col, row },
                cols,
                rows,
            });
        }
    }
    rects
}

impl CellRect {
    /// The rectangle on the ground of `map`, world metres (X east, Y north, the map's
    /// south-west corner at the origin): its lower-left and upper-right corners.
    pub fn extent_m(&self, map: &GridMap) -> [[f64; 2]; 2] {
        let s = map.cell_size_m();
        let x0 = self.top_left.col as f64 * s;
        let y1 = (map.height() - self.top_left.row) as f64 * s;
        [
            [x0, y1 - self.rows as f64 * s],
            [x0 + self.cols as f64 * s, y1],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::formats::diaco_json;

    #[test]
    fn merged_rectangles_cover_every_blocked_cell_once_with_few_boxes() {
        let text = std::fs::read_to_string("maps/liu2017-20x20.json").unwrap();
        let map = diaco_json::parse(&text).unwrap();
        let rects = merge_obstacles(&map);
        let mut count = vec![0u8; map.width() * map.height()];
        for rect in &rects {
            for r in rect.top_left.row..rect.top_left.row + rect.rows {
                for c in rect.top_left.col..rect.top_left.col + rect.cols {
                    assert!(map.is_blocked(Cell { col: c, row: r }));
                    count[r * map.width() + c] += 1;
                }
            }
        }
        let blocked = (0..map.width() * map.height())
            .filter(|&i| map.is_blocked(map.cell_at(i)))
            .count();
        assert_eq!(
            count.iter().map(|&n| usize::from(n)).sum::<usize>(),
            blocked
        );
        assert!(count.iter().all(|&n| n <= 1));
        assert!(
            rects.len() < blocked,
            "{} boxes for {blocked} cells",
            rects.len()
        );
    }
}
