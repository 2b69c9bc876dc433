//! The files a requester uploads to Mechanical Turk, made from a [`Manifest`]:
//!
//! | file | what it is |
//! |---|---|
//! | `mturk/batch.csv` | the HIT batch: `hit_id` and `image_01` ... `image_NN` (image URLs) per row |
//! | `mturk/qualification.csv` | the qualification test as a one-row batch for the same layout |
//! | `mturk/hit-layout.html` | the project layout (Design Layout, Source): the question, links to the instructions, and per image the radio buttons `q01` ... with values `A`, `B`, `same` |
//! | `mturk/qualification-test.xml`, `mturk/qualification-answer-key.xml` | the same test as an auto-graded MTurk qualification type (QuestionForm and AnswerKey, 2005-10-01 schemas; the score is a percentage, so require at least 80 for 4 of 5) |
//! | `public/instructions.html` | the instructions with the worked examples and their answers |
//! | `README.md` | the steps |
//!
//! Results come back as MTurk's batch results CSV: `Input.hit_id` names the HIT and
//! `Answer.q01` ... hold the answers (see [`crate::ingest`]).

use crate::manifest::{Answer, HitEntry, Manifest};
use label::prompt;

/// Escapes text for HTML and XML.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&#39;")
}

/// The form field of a slot (1-based): `q01`.
pub fn field(slot: usize) -> String {
    format!("q{slot:02}")
}

/// The batch column of a slot (1-based): `image_01`.
pub fn column(slot: usize) -> String {
    format!("image_{slot:02}")
}

fn batch(m: &Manifest, hits: &[&HitEntry]) -> String {
    let width = m.settings.per_hit.max(m.settings.qualification_items);
    let mut rows = vec![
        std::iter::once("hit_id".to_string())
            .chain((1..=width).map(column))
            .collect::<Vec<_>>(),
    ];
    for h in hits {
        let mut row = vec![h.id.clone()];
        row.extend((0..width).map(|s| h.items.get(s).map(|&i| m.image_url(i)).unwrap_or_default()));
        rows.push(row);
    }
    crate::csv::write(&rows)
}

/// Every document, as (path inside the HIT folder, contents).
pub fn documents(m: &Manifest) -> Vec<(String, String)> {
    let hits: Vec<&HitEntry> = m.hits.iter().collect();
    vec![
        ("mturk/batch.csv".into(), batch(m, &hits)),
        (
            "mturk/qualification.csv".into(),
            batch(m, &[&m.qualification]),
        ),
        ("mturk/hit-layout.html".into(), layout(m)),
        ("mturk/qualification-test.xml".into(), question_form(m)),
        ("mturk/qualification-answer-key.xml".into(), answer_key(m)),
        ("public/instructions.html".into(), instructions(m)),
        ("README.md".into(), readme(m)),
    ]
}

fn question(m: &Manifest) -> String {
    prompt::question(&m.modality)
}

fn instructions_url(m: &Manifest) -> String {
    format!("{}instructions.html", m.base_url.as_deref().unwrap_or(""))
}

/// The HIT layout: one block per slot, hidden when the batch row leaves its image empty (the
/// qualification uses 5 of the slots).
fn layout(m: &Manifest) -> String {
    let width = m.settings.per_hit.max(m.settings.qualification_items);
    let mut items = String::new();
    for s in 1..=width {
        let (f, c) = (field(s), column(s));
        items.push_str(&format!(
            r#"  <div class="item" data-image="${{{c}}}">
    <p class="n">Image {s}</p>
    <img src="${{{c}}}" alt="Image {s}: two views of a shape with points A and B" width="804">
    <p class="choices">
      <label><input type="radio" name="{f}" value="A" required> A is more likely</label>
      <label><input type="radio" name="{f}" value="B" required> B is more likely</label>
      <label><input type="radio" name="{f}" value="same" required> Same</label>
    </p>
  </div>
"#
        ));
    }
    format!(
        r#"<!-- tactile HIT layout ({modality}). Paste into the project's Design Layout (Source). The
     variables ${{hit_id}} and ${{image_01}} ... come from mturk/batch.csv (or qualification.csv). -->
<script src="https://assets.crowd.aws/crowd-html-elements.js"></script>
<style>
  .tactile {{ font: 15px/1.45 sans-serif; max-width: 860px; }}
  .tactile .item {{ margin: 18px 0; padding-bottom: 12px; border-bottom: 1px solid #ddd; }}
  .tactile .choices label {{ margin-right: 18px; }}
  .tactile .n {{ color: #666; margin: 0; }}
</style>
<crowd-form answer-format="flatten-objects">
<div class="tactile">
  <input type="hidden" name="hit_id" value="${{hit_id}}">
  <h2>Which point is more likely?</h2>
  <p>{question}</p>
  <p>Each image shows the same shape from two sides. {rule} Some images are checks with a
    clear answer. <a href="{instructions}" target="_blank">Read the instructions and the worked
    examples</a> first.</p>
{items}</div>
</crowd-form>
<script>
  // Slots the batch row leaves empty are hidden and not required.
  document.querySelectorAll('.tactile .item').forEach(function (el) {{
    if (!el.getAttribute('data-image')) {{
      el.style.display = 'none';
      el.querySelectorAll('input').forEach(function (i) {{ i.required = false; i.disabled = true; }});
    }}
  }});
</script>
"#,
        modality = escape(&m.modality),
        question = escape(&question(m)),
        rule = escape(prompt::answer_rule(false)),
        instructions = escape(&instructions_url(m)),
    )
}

fn question_form(m: &Manifest) -> String {
    let mut q = String::new();
    for (k, &i) in m.qualification.items.iter().enumerate() {
        let id = field(k + 1);
        q.push_str(&format!(
            r#"  <Question>
    <QuestionIdentifier>{id}</QuestionIdentifier>
    <DisplayName>Image {n}</DisplayName>
    <IsRequired>true</IsRequired>
    <QuestionContent>
      <Binary>
        <MimeType>
          <Type>image</Type>
          <SubType>png</SubType>
        </MimeType>
        <DataURL>{url}</DataURL>
        <AltText>Image {n}: two views of a shape with points A and B</AltText>
      </Binary>
      <Text>Which point is more likely: A, B, or are they the same?</Text>
    </QuestionContent>
    <AnswerSpecification>
      <SelectionAnswer>
        <StyleSuggestion>radiobutton</StyleSuggestion>
        <Selections>
          <Selection><SelectionIdentifier>A</SelectionIdentifier><Text>A is more likely</Text></Selection>
          <Selection><SelectionIdentifier>B</SelectionIdentifier><Text>B is more likely</Text></Selection>
          <Selection><SelectionIdentifier>same</SelectionIdentifier><Text>Same</Text></Selection>
        </Selections>
      </SelectionAnswer>
    </AnswerSpecification>
  </Question>
"#,
            n = k + 1,
            url = escape(&m.image_url(i)),
        ));
    }
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<QuestionForm xmlns="http://mechanicalturk.amazonaws.com/AWSMechanicalTurkDataSchemas/2005-10-01/QuestionForm.xsd">
  <Overview>
    <Title>Qualification: which point is more likely ({modality})</Title>
    <Text>{question} {rule} Answer at least {need} of these {n} correctly to work on the HITs. Instructions with worked examples: {instructions}</Text>
  </Overview>
{q}</QuestionForm>
"#,
        modality = escape(&m.modality),
        question = escape(&question(m)),
        rule = escape(prompt::answer_rule(false)),
        need = m.settings.min_qualification_right,
        n = m.qualification.items.len(),
        instructions = escape(&instructions_url(m)),
    )
}

fn answer_key(m: &Manifest) -> String {
    let mut q = String::new();
    for (k, &i) in m.qualification.items.iter().enumerate() {
        let right = m.images[i].answer.expect("known").as_str();
        q.push_str(&format!(
            "  <Question>\n    <QuestionIdentifier>{}</QuestionIdentifier>\n    <AnswerOption>\n      <SelectionIdentifier>{right}</SelectionIdentifier>\n      <AnswerScore>1</AnswerScore>\n    </AnswerOption>\n  </Question>\n",
            field(k + 1)
        ));
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<AnswerKey xmlns=\"http://mechanicalturk.amazonaws.com/AWSMechanicalTurkDataSchemas/2005-10-01/AnswerKey.xsd\">\n{q}  <QualificationValueMapping>\n    <PercentageMapping>\n      <MaximumSummedScore>{}</MaximumSummedScore>\n    </PercentageMapping>\n  </QualificationValueMapping>\n</AnswerKey>\n",
        m.qualification.items.len()
    )
}

fn instructions(m: &Manifest) -> String {
    let mut examples = String::new();
    for (k, &i) in m.examples.iter().enumerate() {
        let im = &m.images[i];
        let answer = match im.answer {
            Some(Answer::A) => "A: point A is more likely than point B.",
            Some(Answer::B) => "B: point B is more likely than point A.",
            _ => "Same: both points are about as likely.",
        };
        examples.push_str(&format!(
            "<figure>\n  <img src=\"img/{}.png\" alt=\"Example {n}: two views of a shape with points A and B\" width=\"804\">\n  <figcaption>Example {n}. The right answer is <b>{}</b></figcaption>\n</figure>\n",
            im.id,
            escape(answer),
            n = k + 1
        ));
    }
    let grasp = if m.modality == "grasp" {
        "<li>We do not mean grasping the object by one point: think of picking the object up as a \
         whole, and say which point is more likely to be inside your hand.</li>\n"
    } else {
        ""
    };
    format!(
        r#"<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>Instructions: which point is more likely ({modality})</title>
<style>body {{ font: 16px/1.5 sans-serif; max-width: 860px; margin: 24px auto; padding: 0 16px; }}
figure {{ margin: 20px 0; }} figcaption {{ margin-top: 6px; }}</style></head>
<body>
<h1>Which point is more likely?</h1>
<p>{question}</p>
<ul>
<li>Imagine the shape as a real object in front of you, not as a picture. Where its real size is
known, it is written under the views: keep it in mind.</li>
{grasp}<li>Each image shows the same shape from two sides. Point A is marked in red, point B in
blue; a point may be hidden in one of the views.</li>
<li>{rule}</li>
<li>Each HIT has {per_hit} images. Some of them are checks with a clear answer: answer every image
carefully. Before the HITs there is a short test of {qual} images; you need {need} right.</li>
</ul>
<h2>Worked examples</h2>
{examples}</body></html>
"#,
        modality = escape(&m.modality),
        question = escape(&question(m)),
        rule = escape(prompt::answer_rule(false)),
        per_hit = m.settings.per_hit,
        qual = m.qualification.items.len(),
        need = m.settings.min_qualification_right,
    )
}

fn readme(m: &Manifest) -> String {
    let base = m
        .base_url
        .clone()
        .unwrap_or_else(|| "(no --base-url given: the CSVs hold relative image paths; remake with --base-url https://...)".into());
    format!(
        r#"# Mechanical Turk HITs for `{modality}` (made by `tactile hits make`)

{hits} HITs of {per_hit} images ({controls} of them controls with known answers), a qualification
test of {qual} images (pass: {need} right) and {examples} worked examples.

1. Upload everything under `public/` so that it is served at {base}
   (`public/img/*.png` and `public/instructions.html`). Never upload `manifest.json`: it holds
   the answers.
2. Qualification, either way:
   - native: create a qualification type with `mturk/qualification-test.xml` as its test and
     `mturk/qualification-answer-key.xml` as its answer key (the score is a percentage), and
     require a score of at least {pct} on the HITs; or
   - as a HIT: publish `mturk/qualification.csv` with the layout below (one assignment per
     worker) and pass its results to `tactile hits ingest` with the HIT results.
3. Create a project whose layout is `mturk/hit-layout.html` and publish `mturk/batch.csv`.
4. Download the batch results CSV and run

       tactile hits ingest RESULTS.csv [QUALIFICATION_RESULTS.csv] --hits THIS_FOLDER -o rankings.jsonl

   It drops workers with under {need} of {qual} qualification answers right and HITs with under
   {min_controls} of {controls} controls right, reports the rejection rate and each worker's
   agreement with the others, and writes the kept answers as a rankings file for `tactile train`.
"#,
        modality = m.modality,
        hits = m.hits.len(),
        per_hit = m.settings.per_hit,
        controls = m.settings.controls,
        qual = m.qualification.items.len(),
        need = m.settings.min_qualification_right,
        examples = m.examples.len(),
        pct =
            (100 * m.settings.min_qualification_right).div_ceil(m.qualification.items.len().max(1)),
        min_controls = m.settings.min_controls_right,
    )
}
