/* Multi-sensor place recognition (placerec). */
#include <gtest/gtest.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/serialization/CArchive.h>
#include <placerec/obs/CObservationAppearance.h>

using placerec::CObservationAppearance;

TEST(CObservationAppearance, SerializationRoundTrip)
{
	CObservationAppearance a;
	a.sensorLabel = "VIDEO_BOW";
	a.timestamp = mrpt::Clock::fromDouble(1700000000.25);
	a.stream = "video";
	a.vocabulary_id = "sha256:0123abcd";
	a.vocabulary_size = 10000;
	a.word_ids = {9999, 3, 17, 3, 256};
	a.normalise();
	a.sensorPose = mrpt::poses::CPose3D(0.3, 0.1, 1.9, -1.5707963, 0, -1.5707963);
	ASSERT_TRUE(a.isValid());
	EXPECT_EQ(a.word_ids, (std::vector<uint32_t>{3, 17, 256, 9999}));

	mrpt::io::CMemoryStream buf;
	auto ar = mrpt::serialization::archiveFrom(buf);
	ar << a;
	buf.Seek(0);
	auto obj = ar.ReadObject();
	auto b = std::dynamic_pointer_cast<CObservationAppearance>(obj);
	ASSERT_TRUE(b);
	EXPECT_EQ(b->sensorLabel, a.sensorLabel);
	EXPECT_EQ(b->timestamp, a.timestamp);
	EXPECT_EQ(b->stream, "video");
	EXPECT_EQ(b->vocabulary_id, a.vocabulary_id);
	EXPECT_EQ(b->vocabulary_size, 10000u);
	EXPECT_EQ(b->word_ids, a.word_ids);
	EXPECT_NEAR((b->sensorPose - a.sensorPose).norm(), 0.0, 1e-12);
}

TEST(CObservationAppearance, ValidityChecksOrderAndVocabularyBounds)
{
	CObservationAppearance a;
	a.vocabulary_size = 10;
	a.word_ids = {1, 5, 9};
	EXPECT_TRUE(a.isValid());
	a.word_ids = {1, 10};
	EXPECT_FALSE(a.isValid());
	a.word_ids = {5, 1};
	EXPECT_FALSE(a.isValid());
}

TEST(CObservationAppearance, IsRegisteredByName)
{
	// The library registers its classes when loaded.
	auto obj = mrpt::rtti::classFactory("placerec::CObservationAppearance");
	ASSERT_TRUE(obj);
	EXPECT_TRUE(std::dynamic_pointer_cast<CObservationAppearance>(obj));
}
